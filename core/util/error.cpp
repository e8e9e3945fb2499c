#include "core/util/error.h"

namespace roombots {

QString Diagnostic::toString() const {
    return QStringLiteral("%1:%2:%3: %4").arg(file).arg(line).arg(column).arg(message);
}

}  // namespace roombots
