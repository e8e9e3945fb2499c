#include "app/cli/cli_util.h"
#include "app/cli/commands.h"

namespace roombots::cli {

int runOptimize(const QStringList& args) {
    err() << args.value(0) << ": not available yet\n";
    return 2;
}

}  // namespace roombots::cli
