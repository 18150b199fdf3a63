// Small conversions between the model's std::string_view text and Qt strings.
#pragma once

#include <QString>

#include <string>
#include <string_view>

namespace hsui {

inline QString qs(std::string_view text)
{
    return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size()));
}

inline std::string stdString(const QString& text)
{
    return text.toStdString();
}

} // namespace hsui
