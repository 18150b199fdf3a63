// Spin box with significant-digit formatting and visible refusals (see valuespinbox.hpp).
#include "params/valuespinbox.hpp"

#include <QCoreApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QLocale>
#include <QMainWindow>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolTip>

namespace hsui {

ValueSpinBox::ValueSpinBox(QWidget* parent) : QDoubleSpinBox(parent)
{
    setDecimals(16);
    setKeyboardTracking(false);
    setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    setAccelerated(true);
    // A new keystroke starts a new attempt: the red mark goes, the message stays in the status bar.
    connect(lineEdit(), &QLineEdit::textEdited, this, [this] {
        if (!m_problem.isEmpty())
            clearProblem();
    });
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
    if (t.isEmpty() || t == QLatin1String("-") || t == QLatin1String("+") || t.endsWith(QLatin1Char('e')) ||
        t.endsWith(QLatin1String("e-")) || t.endsWith(QLatin1String("e+")))
        return QValidator::Intermediate;
    bool ok = false;
    const double v = QLocale::c().toDouble(t, &ok);
    if (!ok)
        return QValidator::Invalid;
    return (v >= minimum() && v <= maximum()) ? QValidator::Acceptable : QValidator::Intermediate;
}

bool ValueSpinBox::editing() const
{
    return text() != textFromValue(value());
}

QString ValueSpinBox::checkText() const
{
    const QString t = cleanText().trimmed();
    if (m_check)
        return m_check(t);
    // Without an owner's check: the spin box's own range.
    bool ok = false;
    const double v = QLocale::c().toDouble(t, &ok);
    if (ok && v >= minimum() && v <= maximum())
        return {};
    return tr("'%1' is not in [%2, %3]").arg(t, textFromValue(minimum()), textFromValue(maximum()));
}

void ValueSpinBox::showProblem(const QString& message)
{
    if (m_problem.isEmpty())
        m_plainToolTip = toolTip();
    m_problem = message;
    QPalette red = palette();
    red.setColor(QPalette::Base, QColor(255, 214, 214));
    red.setColor(QPalette::Text, QColor(120, 0, 0));
    setPalette(red);
    setToolTip(message.toHtmlEscaped());
    showBalloon(message);
    emit refused(message);
}

void ValueSpinBox::clearProblem()
{
    if (m_problem.isEmpty())
        return;
    m_problem.clear();
    setPalette(QPalette());
    setToolTip(m_plainToolTip);
    QToolTip::hideText();
}

void ValueSpinBox::restoreValue()
{
    const QSignalBlocker block(this);
    lineEdit()->setText(textFromValue(value()));
}

void ValueSpinBox::leaveField()
{
    // Back to the main window's central widget (the plots), where every shortcut works.
    auto* main = qobject_cast<QMainWindow*>(window());
    if (main && main->centralWidget())
        main->centralWidget()->setFocus(Qt::OtherFocusReason);
    else
        clearFocus();
}

bool ValueSpinBox::event(QEvent* event)
{
    // While the user types, the field keeps every key (Ctrl+U, Ctrl+Z, ... as the platform binds
    // them) until Enter or Escape. Otherwise shortcuts pass the field: with Ctrl, Alt or Meta, and
    // Space (which no number contains); other plain keys (digits, '.', '-') stay with the field.
    if (event->type() == QEvent::ShortcutOverride) {
        if (editing()) {
            event->accept();
            return true;
        }
        const auto* key = static_cast<QKeyEvent*>(event);
        const bool chord = key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier);
        if (chord || key->key() == Qt::Key_Space) {
            event->ignore();
            return true;
        }
    }
    return QDoubleSpinBox::event(event);
}

void ValueSpinBox::keyPressEvent(QKeyEvent* event)
{
    switch (event->key()) {
    case Qt::Key_Return:
    case Qt::Key_Enter:
        if (const QString problem = checkText(); !problem.isEmpty()) {
            // Refused: the typed text stays, marked, until fixed or escaped.
            showProblem(problem);
            event->accept();
            return;
        }
        clearProblem();
        QDoubleSpinBox::keyPressEvent(event);
        leaveField();
        return;
    case Qt::Key_Escape:
        clearProblem();
        restoreValue();
        event->accept();
        leaveField();
        return;
    default: QDoubleSpinBox::keyPressEvent(event);
    }
}

void ValueSpinBox::keyReleaseEvent(QKeyEvent* event)
{
    // Any key release hides a tooltip; the balloon of a refusal made on Enter's press comes back.
    QDoubleSpinBox::keyReleaseEvent(event);
    if (!m_problem.isEmpty() && (event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter))
        showBalloon(m_problem);
}

void ValueSpinBox::showBalloon(const QString& message)
{
    // After the events now queued (a status bar update, a toolbar's relayout), which would hide it.
    QTimer::singleShot(0, this, [this, message] {
        if (isVisible())
            QToolTip::showText(mapToGlobal(QPoint(0, height())), message, this);
    });
}

void ValueSpinBox::focusOutEvent(QFocusEvent* event)
{
    // Another window or a popup took the focus (also while this window closes): the typed text
    // stays as it is, unjudged (QAbstractSpinBox would revert it), until the user comes back.
    if (editing() && (event->reason() == Qt::ActiveWindowFocusReason || event->reason() == Qt::PopupFocusReason)) {
        QCoreApplication::sendEvent(lineEdit(), event);
        QWidget::focusOutEvent(event);
        return;
    }
    // Leaving with a refused text: the value stays as it was, and the message says why.
    if (editing()) {
        if (const QString problem = checkText(); !problem.isEmpty()) {
            clearProblem();
            restoreValue();
            showBalloon(problem);
            emit refused(problem);
        }
    }
    QDoubleSpinBox::focusOutEvent(event);
}

} // namespace hsui
