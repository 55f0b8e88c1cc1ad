#!/usr/bin/env bash
# Render each example's HTML report in headless Chromium and check that the network diagram and
# the plots are there and drawn: a probe copy of the page measures every <svg> and polyline after
# layout (getBoundingClientRect, getTotalLength) and the dumped DOM is checked against the run
# report JSON; a screenshot of the page must not be blank (pixel statistics of the PNG).
# Usage: scripts/check-report-in-browser.sh [BUILD_DIR] [--screenshots DIR]
#   BUILD_DIR       where the cedplan binary is (default build)
#   --screenshots   also write a 1200 x 3400 px screenshot of each report as DIR/report-<example>.png
# Needs chromium (Debian package `chromium`; CHROMIUM=path overrides) and python3 (no modules
# beyond the standard library). Exit 0 when every report passes, 1 otherwise.
set -uo pipefail
cd "$(dirname "$0")/.."
build=build
shots=
while [ $# -gt 0 ]; do
  case $1 in
    --screenshots) shots=$2; shift 2 ;;
    *) build=$1; shift ;;
  esac
done
bin=$build/cedplan
chromium=${CHROMIUM:-$(command -v chromium || true)}
[ -x "$bin" ] || { echo "check-report-in-browser: no binary $bin (build first)" >&2; exit 1; }
[ -n "$chromium" ] || { echo "check-report-in-browser: chromium not found (apt-get install chromium)" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Every switch that would make Chromium reach the network or a profile service is off.
browser() {
  local profile; profile=$(mktemp -d "$work/profile.XXXX")
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --disable-extensions \
    --disable-default-apps --hide-scrollbars --user-data-dir="$profile" "$@" 2>"$work/chromium.log"
}

failures=0
for net in examples/six_bus_radial.yaml examples/grid_tied3.yaml examples/star6.yaml examples/six_bus_meshed.yaml; do
  name=$(basename "$net" .yaml)
  html=$work/$name.html
  "$bin" run "$net" --html "$html" -o "$work/$name.json" 2>"$work/$name.err"
  code=$?
  if [ "$code" -gt 1 ] || [ ! -s "$html" ]; then
    echo "FAIL $name: cedplan run exited $code"; cat "$work/$name.err"; failures=$((failures + 1)); continue
  fi
  # The probe: the report plus a script that records what the browser laid out.
  python3 - "$html" "$work/$name.probe.html" <<'PY'
import sys
page = open(sys.argv[1], encoding="utf-8").read()
probe = """<script>
const svgs = [...document.querySelectorAll('svg')].map(s => {
  const r = s.getBoundingClientRect();
  const lines = [...s.querySelectorAll('polyline')].map(p => p.getTotalLength());
  const buses = [...s.querySelectorAll('g.bus-group')].filter(g => g.getBoundingClientRect().width > 0).length;
  const edges = [...s.querySelectorAll('g.line-group line')].filter(l => l.getTotalLength() > 0).length;
  return {cls: s.getAttribute('class'), w: r.width, h: r.height, polylines: lines.length,
          drawn: lines.filter(x => x > 0).length, buses: buses, edges: edges};
});
document.body.setAttribute('data-probe', JSON.stringify(svgs));
</script>
"""
open(sys.argv[2], "w", encoding="utf-8").write(page.replace("</body>", probe + "</body>"))
PY
  browser --dump-dom "file://$work/$name.probe.html" >"$work/$name.dom"
  browser --screenshot="$work/$name.png" --window-size=1400,3000 "file://$html" >/dev/null
  browser --force-device-scale-factor=0.25 --screenshot="$work/$name.small.png" --window-size=1400,3000 \
    "file://$html" >/dev/null
  if python3 - "$name" "$work/$name.json" "$work/$name.dom" "$work/$name.png" "$work/$name.small.png" <<'PY'
import html.parser, json, struct, sys, zlib
name, report_path, dom_path, png_path, small_path = sys.argv[1:]
report = json.load(open(report_path))
dom = open(dom_path, encoding="utf-8").read()
problems = []

class Probe(html.parser.HTMLParser):
    probe = None
    def handle_starttag(self, tag, attrs):
        if tag == "body":
            self.probe = dict(attrs).get("data-probe")
p = Probe(); p.feed(dom)
if p.probe is None:
    sys.exit(f"FAIL {name}: the probe did not run (no data-probe in the dumped DOM)")
svgs = json.loads(p.probe)
diagrams = [s for s in svgs if s["cls"] == "network-diagram"]
charts = [s for s in svgs if s["cls"] == "chart"]
buses = len(report["topology"]["buses"]); lines = len(report["topology"]["lines"])
if not diagrams:
    problems.append("no network diagram")
else:
    d = diagrams[0]
    if d["w"] < 300 or d["h"] < 200: problems.append(f"diagram laid out {d['w']}x{d['h']} px")
    if d["buses"] != buses: problems.append(f"diagram shows {d['buses']} buses, the network has {buses}")
    if d["edges"] < lines: problems.append(f"diagram draws {d['edges']} line strokes for {lines} lines")
# Plots: the report has series, so every plotted scenario has its charts, each with drawn lines.
if not charts: problems.append("no chart")
for i, c in enumerate(charts):
    if c["w"] < 300 or c["h"] < 150: problems.append(f"chart {i} laid out {c['w']}x{c['h']} px")
    if c["polylines"] == 0 or c["drawn"] != c["polylines"]:
        problems.append(f"chart {i}: {c['drawn']} of {c['polylines']} polylines have a length")
status = report["verdict"]["status"]
if f'data-verdict="{status}"' not in dom: problems.append(f"verdict {status} not shown")

def pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n": raise ValueError("not a PNG")
    pos, idat = 8, b""
    while pos < len(data):
        n, = struct.unpack(">I", data[pos:pos + 4]); kind = data[pos + 4:pos + 8]; body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR": w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT": idat += body
    if depth != 8 or interlace != 0 or colour not in (2, 6): raise ValueError("unsupported PNG layout")
    bpp = 3 if colour == 2 else 4
    raw, stride, prev, rows, at = zlib.decompress(idat), w * bpp, bytearray(w * bpp), [], 0
    for _ in range(h):
        f, line = raw[at], bytearray(raw[at + 1:at + 1 + stride]); at += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0; b = prev[i]; c = prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line)); prev = line
    return w, h, bpp, rows

size = len(open(png_path, "rb").read())
if size < 100_000: problems.append(f"screenshot only {size} bytes (a blank page is ~20 kB)")
w, h, bpp, rows = pixels(small_path)
lum = [(r[i] * 299 + r[i + 1] * 587 + r[i + 2] * 114) // 1000 for r in rows for i in range(0, w * bpp, bpp)]
mean = sum(lum) / len(lum)
variance = sum((x - mean) ** 2 for x in lum) / len(lum)
inked = sum(1 for x in lum if x < 200) / len(lum)
colours = len({r[i:i + 3] for r in rows for i in range(0, w * bpp, bpp)})
if variance < 100 or inked < 0.01 or colours < 50:
    problems.append(f"screenshot looks blank: luminance variance {variance:.0f}, {inked:.1%} inked, {colours} colours")
if problems:
    print(f"FAIL {name}: " + "; ".join(problems)); sys.exit(1)
print(f"ok   {name}: verdict {status}; diagram {diagrams[0]['buses']} buses / {diagrams[0]['edges']} line strokes; "
      f"{len(charts)} charts, {sum(c['drawn'] for c in charts)} polylines drawn; screenshot {size // 1000} kB, "
      f"luminance variance {variance:.0f}, {inked:.1%} inked, {colours} colours; HTML "
      f"{len(open(report_path.replace('.json', '.html'), 'rb').read()) // 1000} kB")
PY
  then
    if [ -n "$shots" ]; then  # for docs/: the verdict, diagram, design and the first plots, 1200 px wide
      mkdir -p "$shots"
      browser --screenshot="$shots/report-$name.png" --window-size=1200,3400 "file://$html" >/dev/null
    fi
  else
    failures=$((failures + 1))
  fi
done
[ "$failures" -eq 0 ] || { echo "check-report-in-browser: $failures report(s) failed"; exit 1; }
echo "check-report-in-browser: every report renders with its diagram and plots"
