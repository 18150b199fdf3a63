// The mouse wheel and the context menu of a live plot: its value range (see signalchart.hpp).
#include "plot/signalchart.hpp"

#include <QContextMenuEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QWheelEvent>

#include <cmath>

namespace hsui {

void SignalChart::wheelEvent(QWheelEvent* event)
{
    // Zoom the value axis about its centre; this plot keeps the range from now on.
    const double notches = event->angleDelta().y() / 120.0;
    if (notches == 0)
        return;
    const double factor = std::pow(0.8, notches);
    const double mid = 0.5 * (valueMin() + valueMax());
    const double half = 0.5 * (valueMax() - valueMin()) * factor;
    if (m_autoscale) {
        m_autoscale = false;
        emit autoscaleToggled(false);
    }
    setValueRange(mid - half, mid + half);
    event->accept();
}

void SignalChart::contextMenuEvent(QContextMenuEvent* event)
{
    QMenu menu(this);
    QAction* autoscaleAction = menu.addAction(tr("Autoscale"));
    autoscaleAction->setCheckable(true);
    autoscaleAction->setChecked(m_autoscale);
    QAction* rangeAction = menu.addAction(tr("Fixed range..."));
    QAction* chosen = menu.exec(event->globalPos());
    if (chosen == autoscaleAction) {
        m_autoscale = autoscaleAction->isChecked();
        m_refit = m_autoscale;
        emit autoscaleToggled(m_autoscale);
    } else if (chosen == rangeAction) {
        // A small dialog: minimum and maximum in the displayed unit.
        QDialog dialog(this);
        dialog.setWindowTitle(tr("Value range of %1").arg(m_valueTitle));
        auto* form = new QFormLayout(&dialog);
        auto* low = new QDoubleSpinBox(&dialog);
        auto* high = new QDoubleSpinBox(&dialog);
        for (QDoubleSpinBox* box : {low, high}) {
            box->setDecimals(6);
            box->setRange(-1e12, 1e12);
        }
        low->setValue(valueMin());
        high->setValue(valueMax());
        form->addRow(tr("Minimum"), low);
        form->addRow(tr("Maximum"), high);
        auto* problem = new QLabel(&dialog);
        problem->setStyleSheet(QStringLiteral("color: #b00000"));
        form->addRow(problem);
        auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
        form->addRow(buttons);
        connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
        connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
        // A range the axis cannot show is refused where it is typed, with the reason.
        const auto check = [low, high, problem, buttons] {
            const bool ok = high->value() > low->value();
            problem->setText(
                ok ? QString() : tr("The minimum (%1) must be below the maximum (%2).").arg(low->text(), high->text()));
            problem->setVisible(!ok);
            buttons->button(QDialogButtonBox::Ok)->setEnabled(ok);
        };
        connect(low, &QDoubleSpinBox::valueChanged, &dialog, check);
        connect(high, &QDoubleSpinBox::valueChanged, &dialog, check);
        check();
        if (dialog.exec() == QDialog::Accepted && high->value() > low->value()) {
            m_autoscale = false;
            setValueRange(low->value(), high->value());
            emit autoscaleToggled(false);
        }
    }
    event->accept();
}

} // namespace hsui
