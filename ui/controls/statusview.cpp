// Status bar read-outs (see statusview.hpp).
#include "controls/statusview.hpp"

#include "units/displayunits.hpp"
#include "qtext.hpp"

#include <QLabel>
#include <QStatusBar>
#include <QStringList>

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
    m_warnings = add(tr("Warnings from the model"), 200);
    m_time = add(tr("Simulated time, nondimensional (T_c) and physical"), 200);
    m_speed = add(tr("Achieved simulated time per wall time"), 120);
    m_stuck = add(tr("Fraction of the plotted window spent stuck"), 120);
    m_events = add(tr("Events since the reset: sticks, breakaways, reversals, stop hits, cavitation starts"), 220);
    m_history = add(tr("Recorded samples against the history cap (oldest dropped beyond it)"), 170);
}

void StatusView::update(const ModelStatus& status, const History& history, double timeScale, double window)
{
    m_time->setText(tr("t = %1 T_c = %2 s").arg(formatDisplay(status.time), formatDisplay(status.time * timeScale)));
    m_speed->setText(status.running ? tr("speed %1x").arg(QString::number(status.achievedSpeed, 'g', 3)) : tr("paused"));

    // Stuck fraction over the plotted window.
    std::size_t stuck = 0, total = 0;
    if (!history.empty()) {
        for (std::size_t i = history.lowerBound(history.back().t - window); i < history.size(); ++i, ++total)
            stuck += history.at(i).stuck() ? 1 : 0;
    }
    m_stuck->setText(tr("stuck %1 %").arg(total ? QString::number(100.0 * static_cast<double>(stuck) / static_cast<double>(total), 'f', 1) : QStringLiteral("-")));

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
    m_warnings->setText(warnings.isEmpty() ? tr("no warnings") : warnings.join(QStringLiteral("; ")));
    m_warnings->setStyleSheet(warnings.isEmpty() ? QString() : QStringLiteral("color: #b04000"));
}

QString StatusView::warningsText() const
{
    return m_warnings->text();
}

} // namespace hsui
