// Status bar read-outs (see statusview.hpp).
#include "controls/statusview.hpp"

#include "units/displayunits.hpp"
#include "qtext.hpp"

#include <QFontMetrics>
#include <QLabel>
#include <QStatusBar>
#include <QStringList>

#include <algorithm>

namespace hsui {

StatusView::StatusView(QStatusBar& bar, QObject* parent) : QObject(parent)
{
    auto add = [&bar](const QString& tip, int width) {
        auto* label = new QLabel(&bar);
        label->setToolTip(tip);
        label->setMinimumWidth(width);
        bar.addPermanentWidget(label);
        return label;
    };
    // Widths from the font, for typical texts, so that the labels do not jump as the numbers change.
    const QFontMetrics fm = bar.fontMetrics();
    auto widthOf = [&fm](const char* sample) { return fm.horizontalAdvance(QString::fromLatin1(sample)) + 8; };
    m_warnings = add(tr("Warnings from the model"), widthOf("no warnings"));
    m_warnings->setMaximumWidth(warningWidth + 8);
    m_time = add(tr("Simulated time, nondimensional (T_c) and physical"), widthOf("t = 1234.56 T_c = 1.23456 s"));
    m_speed = add(tr("Achieved simulated time per wall time"), widthOf("speed 0.02x"));
    m_stuck = add(tr("Fraction of the plotted window spent stuck"), widthOf("stuck 10.0 %"));
    m_events = add(tr("Events since the reset: sticks, breakaways, reversals, stop hits, cavitation starts"),
                   widthOf("stick 55, break 55, rev 55, stop 0, cav 0"));
    m_history = add(tr("Recorded samples against the history cap (oldest dropped beyond it)"),
                    widthOf("history 99999 / 1000000"));

    // A temporary message longer than the room left of the read-outs is cut with an ellipsis (the
    // whole text in the status bar's tooltip) instead of running into "no warnings".
    // (By value: the signal passes a reference to the bar's own text, which showMessage replaces.)
    connect(&bar, &QStatusBar::messageChanged, this, [this, &bar](QString message) {
        if (m_eliding || (!m_elidedShown.isEmpty() && message == m_elidedShown))
            return; // the cut text this handler showed: the tooltip keeps the whole one
        m_elidedShown.clear();
        bar.setToolTip(message);
        if (message.isEmpty())
            return;
        int room = bar.width() - 16;
        for (const QLabel* label : {m_warnings, m_time, m_speed, m_stuck, m_events, m_history})
            if (label->isVisible())
                room = std::min(room, label->x() - 16);
        const QString elided = bar.fontMetrics().elidedText(message, Qt::ElideRight, std::max(room, 40));
        if (elided == message)
            return;
        m_eliding = true;
        m_elidedShown = elided;
        bar.showMessage(elided, elidedMessageMs);
        m_eliding = false;
        bar.setToolTip(message);
    });
}

namespace {
bool isStuck(const hs::Sample& s)
{
    return s.stuck();
}
} // namespace

void StatusView::update(const ModelStatus& status, const History& history, double timeScale, double window)
{
    m_time->setText(tr("t = %1 T_c = %2 s").arg(formatDisplay(status.time), formatDisplay(status.time * timeScale)));
    showSpeed(status);

    // Stuck fraction over the plotted window (counted incrementally).
    const auto [stuck, total] = m_stuckCount.update(history, window, isStuck);
    m_stuck->setText(
        tr("stuck %1 %")
            .arg(total ? QString::number(100.0 * static_cast<double>(stuck) / static_cast<double>(total), 'f', 1)
                       : QStringLiteral("-")));

    const hs::Counters& c = status.counters;
    m_events->setText(tr("stick %1, break %2, rev %3, stop %4, cav %5")
                          .arg(c.eventCount(hs::EventKind::Stick))
                          .arg(c.eventCount(hs::EventKind::Breakaway))
                          .arg(c.eventCount(hs::EventKind::Reversal))
                          .arg(c.eventCount(hs::EventKind::StopHit))
                          .arg(c.eventCount(hs::EventKind::CavitationStart)));
    m_history->setText(tr("history %1 / %2").arg(history.size()).arg(history.capacity()));

    QStringList warnings;
    for (const auto& w : status.warnings)
        warnings << QString::fromStdString(w);
    // A long warning is cut to its label (all of it in the tooltip): the messages keep their room.
    const QString text = warnings.isEmpty() ? tr("no warnings") : warnings.join(QStringLiteral("; "));
    m_warningsText = text;
    m_warnings->setText(m_warnings->fontMetrics().elidedText(text, Qt::ElideRight, warningWidth));
    m_warnings->setToolTip(warnings.isEmpty() ? tr("Warnings from the model") : text);
    m_warnings->setStyleSheet(warnings.isEmpty() ? QString() : QStringLiteral("color: #b04000"));
}

void StatusView::showSpeed(const ModelStatus& status)
{
    if (!status.running) {
        m_speed->setText(tr("paused"));
        m_speed->setToolTip(tr("Achieved simulated time per wall time"));
        return;
    }
    QString text = tr("speed %1").arg(formatSpeed(status.achievedSpeed));
    QString tip = tr("Achieved simulated time per wall time");
    // Short of the speed asked for: say what holds it back.
    const bool short_ = status.targetSpeed > 0 && status.achievedSpeed < 0.8 * status.targetSpeed;
    if (status.limit == ModelStatus::Limit::Machine && (short_ || status.targetSpeed == 0)) {
        text +=
            status.targetSpeed > 0 ? tr(" of %1: CPU-bound").arg(formatSpeed(status.targetSpeed)) : tr(": CPU-bound");
        tip = tr("The model thread uses all of its time and still lags the speed asked for: each simulated second "
                 "costs this many integration steps and events (stiff parameters, fast inputs, many stick-slip "
                 "events). Lower the speed, or accept this rate.");
    } else if (status.limit == ModelStatus::Limit::Display && short_) {
        text += tr(" of %1: display-bound").arg(formatSpeed(status.targetSpeed));
        tip = tr("The model waits for the plots to take its samples: each output step is drawn, and at this speed "
                 "the display cannot take more per frame. A larger output step would go faster.");
    }
    m_speed->setText(text);
    m_speed->setToolTip(tip);
}

QString StatusView::warningsText() const
{
    return m_warningsText;
}

QString StatusView::speedText() const
{
    return m_speed->text();
}

} // namespace hsui
