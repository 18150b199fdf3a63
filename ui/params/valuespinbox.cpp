// Spin box with significant-digit formatting (see valuespinbox.hpp).
#include "params/valuespinbox.hpp"

#include <QLocale>

namespace hsui {

ValueSpinBox::ValueSpinBox(QWidget* parent) : QDoubleSpinBox(parent)
{
    setDecimals(16);
    setKeyboardTracking(false);
    setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    setAccelerated(true);
}

QString ValueSpinBox::textFromValue(double value) const
{
    return QLocale::c().toString(value, 'g', 6);
}

double ValueSpinBox::valueFromText(const QString& text) const
{
    return QLocale::c().toDouble(text.trimmed());
}

QValidator::State ValueSpinBox::validate(QString& text, int& pos) const
{
    Q_UNUSED(pos);
    const QString t = text.trimmed();
    if (t.isEmpty() || t == QLatin1String("-") || t == QLatin1String("+") || t.endsWith(QLatin1Char('e'))
        || t.endsWith(QLatin1String("e-")) || t.endsWith(QLatin1String("e+")))
        return QValidator::Intermediate;
    bool ok = false;
    const double v = QLocale::c().toDouble(t, &ok);
    if (!ok)
        return QValidator::Invalid;
    return (v >= minimum() && v <= maximum()) ? QValidator::Acceptable : QValidator::Intermediate;
}

} // namespace hsui
