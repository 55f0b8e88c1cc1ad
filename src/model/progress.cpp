#include "cedplan/model/progress.hpp"

namespace cedplan {

const char* toString(ProgressStage stage) {
  switch (stage) {
    case ProgressStage::Search: return "search";
    case ProgressStage::Rating: return "rating";
    case ProgressStage::Verification: return "verify";
    case ProgressStage::Batch: return "batch";
  }
  return "?";
}

}  // namespace cedplan
