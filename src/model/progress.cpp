#include "cedplan/model/progress.hpp"

namespace cedplan {

}  // namespace cedplan
