#include "steerfeel/version.h"

namespace steerfeel {

const char* VersionString() { return STEERFEEL_VERSION; }

}  // namespace steerfeel
