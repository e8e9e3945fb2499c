#pragma once
// Errors a user can cause (bad files, bad settings, bad arguments) are reported as
// roombots::Error carrying a message the user can act on. Programmer bugs are asserts.

#include <QString>
#include <stdexcept>

namespace roombots {

/// An error caused by user input. what() is UTF-8; message() is the same text as QString.
class Error : public std::runtime_error {
public:
    /// subject: the id of what the message is about (a neuron, a module), so a reader can
    /// point at it in the file without parsing the message; empty when there is none.
    explicit Error(const QString& message, const QString& subject = QString())
        : std::runtime_error(message.toStdString()), message_(message), subject_(subject) {}
    const QString& message() const { return message_; }
    const QString& subject() const { return subject_; }

private:
    QString message_;
    QString subject_;
};

/// One problem found in an input file, located as file:line:column.
struct Diagnostic {
    QString file;
    int line = 0;    ///< 1-based; 0 when unknown
    int column = 0;  ///< 1-based; 0 when unknown
    QString message;

    /// "file:line:column: message", the form compilers use, so editors can jump to it (the
    /// parts that are unknown left out).
    QString toString() const;
};

}  // namespace roombots
