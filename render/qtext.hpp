// Small conversions between the model's std::string_view text and Qt strings.
#pragma once

#include <QString>
#include <QStringList>

#include <string>
#include <string_view>
#include <vector>

namespace hsui {

inline QString qs(std::string_view text)
{
    return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size()));
}

// The model's names (a choice's, the fit stages') for a combo box or a message.
inline QStringList qsList(const std::vector<std::string_view>& texts)
{
    QStringList list;
    for (const std::string_view text : texts)
        list << qs(text);
    return list;
}

inline std::string stdString(const QString& text)
{
    return text.toStdString();
}

} // namespace hsui
