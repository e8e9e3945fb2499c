#include "core/util/error.h"

namespace roombots {

QString Diagnostic::toString() const {
    // only what is known: "file:line:column: ", "file:line: ", "file: " or nothing
    if (file.isEmpty())
        return message;
    if (line <= 0)
        return QStringLiteral("%1: %2").arg(file, message);
    if (column <= 0)
        return QStringLiteral("%1:%2: %3").arg(file).arg(line).arg(message);
    return QStringLiteral("%1:%2:%3: %4").arg(file).arg(line).arg(column).arg(message);
}

}  // namespace roombots
