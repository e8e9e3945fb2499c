#pragma once
// Errors a user can cause (bad files, bad settings, bad arguments) are reported as
// roombots::Error carrying a message the user can act on. Programmer bugs are asserts.

#include <QString>
#include <stdexcept>

namespace roombots {

/// An error caused by user input. what() is UTF-8; message() is the same text as QString.
class Error : public std::runtime_error {
public:
    explicit Error(const QString& message)
        : std::runtime_error(message.toStdString()), message_(message) {}
    const QString& message() const { return message_; }

private:
    QString message_;
};

/// One problem found in an input file, located as file:line:column.
struct Diagnostic {
    QString file;
    int line = 0;    ///< 1-based; 0 when unknown
    int column = 0;  ///< 1-based; 0 when unknown
    QString message;

    /// "file:line:column: message", the form compilers use, so editors can jump to it.
    QString toString() const;
};

}  // namespace roombots
