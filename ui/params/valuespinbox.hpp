// A QDoubleSpinBox that shows values with six significant digits (also 1e-08 and 1.5e+03), so
// that every row of the parameter panel, from tolerances to stroke targets, reads naturally.
//
// Typed input is never reverted silently. QDoubleSpinBox itself would: its validator calls an
// out-of-range number Intermediate, and Enter or leaving the field then restores the old value
// without a word. Here Enter first asks the check (set by the owner: the table's range and
// rules); a refused text stays in the field, which turns red and shows the message in a balloon
// and its tooltip, until the user fixes it or presses Escape (which restores the value). Leaving
// the field for another field with a refused text restores the value and shows the message too;
// switching to another window keeps the typed text as it is. Every message goes
// out through refused() as well (for the status bar).
//
// Keys: after Enter or Escape the focus leaves the field (to the main window's central widget),
// so that the window's shortcuts work again. While the field has focus but no uncommitted edit,
// shortcuts with Ctrl, Alt or Meta and Space reach the window; with an uncommitted edit the field
// keeps every key until Enter or Escape (Ctrl+U clears the line on X11, Ctrl+Z undoes the typing).
#pragma once

#include <QDoubleSpinBox>

#include <functional>

namespace hsui {

class ValueSpinBox : public QDoubleSpinBox {
    Q_OBJECT
public:
    // The problem with a typed text (its value in the shown units when it reads as a number), or
    // an empty string when the text may be committed.
    using Check = std::function<QString(const QString& text)>;

    explicit ValueSpinBox(QWidget* parent = nullptr);

    QString textFromValue(double value) const override;
    double valueFromText(const QString& text) const override;
    QValidator::State validate(QString& text, int& pos) const override;

    void setCheck(Check check) { m_check = std::move(check); }
    // Mark the field refused with this message (red, balloon, tooltip) and emit refused().
    void showProblem(const QString& message);
    void clearProblem();
    QString problem() const { return m_problem; }
    // True while the text differs from the committed value (the user is typing).
    bool editing() const;

signals:
    void refused(const QString& message);

protected:
    bool event(QEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void focusOutEvent(QFocusEvent* event) override;

private:
    QString checkText() const;
    void showBalloon(const QString& message);
    void restoreValue();
    void leaveField();

    Check m_check;
    QString m_problem;
    QString m_plainToolTip;
};

} // namespace hsui
