// A QDoubleSpinBox that shows values with six significant digits (also 1e-08 and 1.5e+03), so
// that every row of the parameter panel, from tolerances to stroke targets, reads naturally.
#pragma once

#include <QDoubleSpinBox>

namespace hsui {

class ValueSpinBox : public QDoubleSpinBox {
    Q_OBJECT
public:
    explicit ValueSpinBox(QWidget* parent = nullptr);

    QString textFromValue(double value) const override;
    double valueFromText(const QString& text) const override;
    QValidator::State validate(QString& text, int& pos) const override;
};

} // namespace hsui
