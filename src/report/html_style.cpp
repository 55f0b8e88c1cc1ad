#include "html_style.hpp"

namespace cedplan::html {

std::string_view styleSheet() {
  return R"css(
body { font-family: "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: #1f2937; margin: 0; background: #f9fafb; }
main { max-width: 1180px; margin: 0 auto; padding: 16px 20px 48px; background: #fff; }
h1 { font-size: 22px; margin: 8px 0 4px; } h2 { font-size: 18px; margin: 28px 0 8px; border-bottom: 1px solid #e5e7eb; padding-bottom: 4px; }
h3 { font-size: 16px; margin: 22px 0 6px; } h4 { font-size: 13px; margin: 4px 0; }
.sub { color: #4b5563; margin: 0 0 12px; font-size: 13px; }
table { border-collapse: collapse; font-size: 12.5px; margin: 6px 0 10px; }
th, td { border: 1px solid #e5e7eb; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f3f4f6; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.ok { color: #166534; font-weight: bold; } .bad { color: #b91c1c; font-weight: bold; } .warn { color: #92400e; font-weight: bold; }
.verdict { border: 2px solid; border-radius: 6px; padding: 10px 16px; margin: 12px 0; }
.verdict.valid { border-color: #16a34a; background: #f0fdf4; } .verdict.invalid { border-color: #dc2626; background: #fef2f2; }
.verdict.needs_larger_ced_rating { border-color: #d97706; background: #fffbeb; } .verdict.interrupted { border-color: #6b7280; background: #f3f4f6; }
.verdict .status { font-size: 20px; font-weight: bold; } .verdict .why { margin: 4px 0 8px; }
.verdict table { background: #fff; } .verdict ul { margin: 4px 0; padding-left: 20px; font-size: 13px; }
.note { background: #eff6ff; border-left: 4px solid #3b82f6; padding: 6px 10px; font-size: 13px; }
.tag { font-size: 11px; background: #e5e7eb; border-radius: 3px; padding: 1px 5px; font-weight: normal; }
.why { font-size: 12px; color: #6b7280; font-weight: normal; }
.facts { display: flex; gap: 28px; font-size: 12.5px; } .facts ul { margin: 2px 0; padding-left: 16px; }
.chart-row { display: flex; gap: 12px; margin: 4px 0; } .chart-cell { margin: 0; flex: 0 0 560px; }
.chart-row.heads div { flex: 0 0 560px; font-weight: bold; font-size: 13px; text-align: center; background: #f3f4f6; padding: 2px; }
div.chart-cell.note { align-self: center; }
figure.diagram { margin: 6px 0; }
.cols { display: flex; gap: 36px; align-items: flex-start; flex-wrap: wrap; }
svg text { font-size: 11px; fill: #1f2937; }
svg .chart-title { font-size: 12.5px; font-weight: bold; } svg .axis-label { font-size: 11.5px; }
svg .grid line { stroke: #e5e7eb; stroke-width: 1; } svg .frame { fill: none; stroke: #9ca3af; }
svg polyline.series { fill: none; stroke-width: 1.6; stroke-linejoin: round; }
svg .reference { stroke-width: 1.2; } svg .reference-label { font-size: 10px; }
svg .legend line, svg .diagram-legend line { stroke-width: 2.5; } svg .no-data { fill: #9ca3af; }
svg .line { stroke: #6b7280; stroke-width: 2.5; } svg .line.key { stroke: #d35400; stroke-width: 6; }
svg .line.exceeds { stroke: #c0392b; stroke-width: 3.5; }
svg .cut-line, svg .cut-bar { stroke: #c0392b; stroke-width: 3; fill: none; }
svg .line-label { font-size: 10.5px; paint-order: stroke; stroke: #fff; stroke-width: 3px; stroke-linejoin: round; }
svg .line-label.key { fill: #a04000; font-weight: bold; } svg .line-label.exceeds { fill: #b91c1c; }
svg .bus { fill: #dbeafe; stroke: #1e3a8a; stroke-width: 1.5; } svg .bus.storage { fill: #dcfce7; stroke: #166534; }
svg .bus.load { fill: #fef3c7; stroke: #92400e; } svg .bus.passive { fill: #e5e7eb; stroke: #4b5563; }
svg .bus.infinite { fill: #ede9fe; stroke: #5b21b6; } svg .bus.ced { stroke: #d35400; stroke-width: 4; }
svg .bus-label { font-size: 12px; font-weight: bold; } svg .ced-label { font-size: 11px; fill: #a04000; font-weight: bold; paint-order: stroke; stroke: #fff; stroke-width: 3px; }
svg .cut-caption { fill: #991b1b; font-size: 11.5px; }
@media print { main { max-width: none; } section, figure, table { break-inside: avoid; } }
)css";
}

}  // namespace cedplan::html
