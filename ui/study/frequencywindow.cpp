// The frequency response window (see frequencywindow.hpp).
#include "study/frequencywindow.hpp"

#include "io/exportdialog.hpp"
#include "atomic_file.hpp"
#include "memory_budget.hpp"
#include "study_io.hpp"
#include "figurestyle.hpp"
#include "plot/frequencychart.hpp"
#include "qtext.hpp"
#include "study/studyrunner.hpp"
#include "units/displayunits.hpp"

#include <QCheckBox>
#include <QDir>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QFile>
#include <QSpinBox>
#include <QSplitter>
#include <QGuiApplication>
#include <QScreen>
#include <QShortcut>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsui {

namespace {
constexpr double kDegrees = 180.0 / std::numbers::pi;

QString complexText(std::complex<double> z)
{
    // Round-off next to zero shown as zero.
    const double scale = 1e-12 * std::max(1.0, std::abs(z));
    z = {std::abs(z.real()) < scale ? 0.0 : z.real(), std::abs(z.imag()) < scale ? 0.0 : z.imag()};
    return QStringLiteral("%1 %2 %3j")
        .arg(z.real(), 0, 'g', 5)
        .arg(z.imag() < 0 ? QLatin1Char('-') : QLatin1Char('+'))
        .arg(std::abs(z.imag()), 0, 'g', 5);
}

// The linear response on a fine grid over the measured range, so that a sharp resonance shows
// (its phases unwrapped by the model's one rule, hs::unwrapPhases).
std::vector<hs::ResponsePoint> fineLinearResponse(const hs::FrequencyResponse& r, bool logarithmic)
{
    if (!r.linear.error.empty() || r.points.empty())
        return {};
    const double from = r.points.front().omega, to = r.points.back().omega;
    return hs::linearResponse(r.linear, hs::frequencyGrid(from, to, to > from ? 400 : 1, logarithmic));
}
} // namespace

FrequencyWindow::FrequencyWindow(QWidget* parent) : QWidget(parent, Qt::Window)
{
    setWindowTitle(tr("Frequency response of the fundamental"));
    m_runner = new StudyRunner(this);
    auto* layout = new QVBoxLayout(this);

    // The sweep: from, to, points, spacing; Run, Cancel, Export.
    auto* form = new QHBoxLayout();
    // The model's default sweep (hs::FrequencyResponseOptions), as the CLI and Python take it.
    const hs::FrequencyResponseOptions defaults;
    m_from = new QLineEdit(qs(hs::formatNumber(defaults.omegaFrom)), this);
    m_to = new QLineEdit(qs(hs::formatNumber(defaults.omegaTo)), this);
    m_points = new QSpinBox(this);
    m_points->setRange(1, 200);
    m_points->setValue(defaults.points);
    m_log = new QCheckBox(tr("log spacing"), this);
    m_log->setChecked(defaults.logarithmic);
    m_bar.run = new QPushButton(tr("Run"), this);
    m_bar.cancel = new QPushButton(tr("Cancel"), this);
    m_export = new QPushButton(tr("Export CSV..."), this);
    form->addWidget(new QLabel(tr("w from"), this));
    form->addWidget(m_from);
    form->addWidget(new QLabel(tr("to"), this));
    form->addWidget(m_to);
    m_frequencyUnit = new QLabel(this);
    form->addWidget(m_frequencyUnit);
    form->addWidget(new QLabel(tr("points"), this));
    form->addWidget(m_points);
    form->addWidget(m_log);
    form->addWidget(m_bar.run);
    form->addWidget(m_bar.cancel);
    form->addWidget(m_export);
    form->addStretch(1);
    // A window of its own: a Close button and Escape close it (a running sweep goes on).
    m_close = new QPushButton(tr("Close"), this);
    form->addWidget(m_close);
    connect(m_close, &QPushButton::clicked, this, &QWidget::close);
    auto* escape = new QShortcut(QKeySequence(Qt::Key_Escape), this);
    connect(escape, &QShortcut::activated, this, &QWidget::close);
    layout->addLayout(form);
    auto* status = new QHBoxLayout();
    m_bar.progress = new QProgressBar(this);
    m_bar.message = new QLabel(this);
    m_bar.message->setWordWrap(true);
    status->addWidget(m_bar.progress, 1);
    status->addWidget(m_bar.message, 2);
    layout->addLayout(status);

    // Plots on the left, the numbers on the right.
    auto* body = new QHBoxLayout();
    auto* plots = new QSplitter(Qt::Vertical, this);
    m_amplitude = new FrequencyChart(plots);
    m_phase = new FrequencyChart(plots);
    plots->addWidget(m_amplitude);
    plots->addWidget(m_phase);
    m_numbers = new QLabel(this);
    m_numbers->setWordWrap(true);
    m_numbers->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_numbers->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    m_numbers->setMinimumWidth(260);
    m_numbers->setMaximumWidth(320);
    body->addWidget(plots, 1);
    body->addWidget(m_numbers);
    layout->addLayout(body, 1);
    // 1200x800 where it fits; on a smaller screen all of it, its frame included.
    const QScreen* screen = parent && parent->screen() ? parent->screen() : QGuiApplication::primaryScreen();
    const QSize room = screen ? screen->availableGeometry().size() - QSize(16, 48) : QSize(1200, 800);
    resize(QSize(1200, 800).boundedTo(room));

    connect(m_bar.run, &QPushButton::clicked, this, [this] { start(); });
    connect(m_bar.cancel, &QPushButton::clicked, this, &FrequencyWindow::cancel);
    connect(m_export, &QPushButton::clicked, this, [this] {
        const QString path =
            askSavePath(this, tr("Export frequency response"), QStringLiteral("freqresp.csv"), tr("CSV files (*.csv)"));
        if (path.isEmpty())
            return;
        const QString error = exportCsv(path);
        if (error.isEmpty())
            rememberExportFolder(path);
        showMessage(error.isEmpty() ? tr("Wrote %1").arg(QDir::toNativeSeparators(path)) : error, !error.isEmpty());
    });
    connect(m_runner, &StudyRunner::progress, this, [this](int done, int total) {
        m_bar.showProgress(done, total);
        m_bar.message->setText(tr("%1 of %2 frequencies done").arg(done).arg(total));
    });
    connect(m_runner, &StudyRunner::finished, this, &FrequencyWindow::onFinished);
    setRunning(false);
    showUnits();
}

void FrequencyWindow::setUnits(const DisplayUnits* units)
{
    if (m_units == units)
        return;
    if (m_units)
        disconnect(m_units, nullptr, this, nullptr);
    m_units = units;
    if (m_units)
        connect(m_units, &DisplayUnits::changed, this, &FrequencyWindow::showUnits);
    showUnits();
}

double FrequencyWindow::frequencyFactor() const
{
    return m_units ? m_units->factor(hs::PhysicalDim::Frequency) : 1.0;
}

double FrequencyWindow::velocityRatioFactor() const
{
    return m_units ? m_units->factor(hs::PhysicalDim::Velocity) / m_units->factor(hs::PhysicalDim::SpoolLength) : 1.0;
}

double FrequencyWindow::pressureRatioFactor() const
{
    return m_units ? m_units->factor(hs::PhysicalDim::Pressure) / m_units->factor(hs::PhysicalDim::SpoolLength) : 1.0;
}

QString FrequencyWindow::frequencyAxisTitle(bool logarithmic) const
{
    if (m_units && m_units->physical())
        return logarithmic ? tr("input frequency w [rad/s] (log)") : tr("input frequency w [rad/s]");
    return logarithmic ? tr("input frequency w (nondimensional, log)") : tr("input frequency w (nondimensional)");
}

QString FrequencyWindow::ratioAxisTitle() const
{
    if (m_units && m_units->physical())
        return tr("|X<sub>1</sub>| / A per mm");
    return tr("|X<sub>1</sub>| / A");
}

void FrequencyWindow::showUnits()
{
    // The form's frequencies keep their value: read in the units they were typed in, shown anew.
    const double factor = frequencyFactor();
    if (factor != m_shownFrequencyFactor) {
        for (QLineEdit* field : {m_from, m_to}) {
            bool ok = false;
            const double shown = field->text().toDouble(&ok);
            if (ok)
                field->setText(QString::number(shown / m_shownFrequencyFactor * factor, 'g', 6));
        }
        m_shownFrequencyFactor = factor;
    }
    const bool physical = m_units && m_units->physical();
    m_frequencyUnit->setText(physical ? tr("rad/s") : QString());
    m_frequencyUnit->setVisible(physical);
    const bool logarithmic = m_result.points.empty() ? m_log->isChecked() : m_resultLogarithmic;
    m_amplitude->setAxisTitles(frequencyAxisTitle(logarithmic), ratioAxisTitle());
    m_phase->setAxisTitles(frequencyAxisTitle(logarithmic), tr("phase of X<sub>1</sub> [deg]"));
    showResult();
    showNumbers();
}

void FrequencyWindow::setBaseParameters(const hs::Parameters& p)
{
    m_base = p;
    showNumbers();
}

void FrequencyWindow::setSweep(double from, double to, int points, bool logarithmic)
{
    m_from->setText(QString::number(from * m_shownFrequencyFactor, 'g', 17));
    m_to->setText(QString::number(to * m_shownFrequencyFactor, 'g', 17));
    m_points->setValue(points);
    m_log->setChecked(logarithmic);
}

QString FrequencyWindow::readOptions(hs::FrequencyResponseOptions& out) const
{
    // The numbers; their limits are the model's (hs::checkFrequencyLimits, as for the CLI).
    bool ok = false;
    out.omegaFrom = m_from->text().toDouble(&ok) / m_shownFrequencyFactor;
    if (!ok)
        return tr("w from = '%1': not a number").arg(m_from->text());
    out.omegaTo = m_to->text().toDouble(&ok) / m_shownFrequencyFactor;
    if (!ok)
        return tr("w to = '%1': not a number").arg(m_to->text());
    out.points = m_points->value();
    out.logarithmic = m_log->isChecked();
    return qs(hs::checkFrequencyLimits(out));
}

QString FrequencyWindow::start()
{
    if (m_runner->busy())
        return tr("A sweep is running");
    hs::FrequencyResponseOptions fr;
    if (QString e = readOptions(fr); !e.isEmpty()) {
        showMessage(e, true);
        return e;
    }
    // What the runs may hold (memory_budget.hpp) against the cap, before anything runs.
    if (std::string e = hs::checkMemory("The frequency response", hs::frequencyResponseMemory(fr, hs::studyWorkers()),
                                        hs::memoryCap(), "");
        !e.empty()) {
        const QString text = qs(e) + tr(". Nothing was started: use fewer points, or raise the cap with %1 (set "
                                        "before the GUI starts).")
                                         .arg(qs(hs::capWaysOut({})));
        showMessage(text, true);
        return text;
    }
    m_runner->startFrequencyResponse(m_base, fr);
    m_bar.showProgress(0, fr.points);
    showMessage(tr("Running %1 frequencies...").arg(fr.points), false);
    m_runLogarithmic = fr.logarithmic;
    m_amplitude->setLogarithmic(fr.logarithmic);
    m_phase->setLogarithmic(fr.logarithmic);
    m_amplitude->setAxisTitles(frequencyAxisTitle(fr.logarithmic), ratioAxisTitle());
    m_phase->setAxisTitles(frequencyAxisTitle(fr.logarithmic), tr("phase of X<sub>1</sub> [deg]"));
    setRunning(true);
    return {};
}

void FrequencyWindow::cancel()
{
    m_runner->cancel();
}

void FrequencyWindow::onFinished()
{
    setRunning(false);
    m_result = m_runner->frequencyResult();
    m_resultLogarithmic = m_runLogarithmic;
    if (!m_result.error.empty()) {
        showMessage(qs(m_result.error), true);
    } else {
        // Failed points are named; a cancelled sweep shows the points that finished.
        QStringList notes;
        for (const hs::FrequencyPoint& pt : m_result.points) {
            if (pt.status != hs::AdvanceStatus::Ok)
                notes << tr("w = %1: %2").arg(frequencyText(pt.omega)).arg(qs(pt.message));
            else if (!pt.steady)
                notes << tr("w = %1 not steady after %2 cycles").arg(frequencyText(pt.omega)).arg(pt.cycles);
        }
        QString text = m_result.cancelled ? tr("Cancelled: %1 frequencies done.").arg(m_result.points.size())
                                          : tr("%1 frequencies done.").arg(m_result.points.size());
        if (!notes.isEmpty())
            text += QLatin1Char(' ') + notes.join(QStringLiteral("; "));
        showMessage(text, false);
    }
    showResult();
    showNumbers();
    emit done();
}

void FrequencyWindow::showResult()
{
    // Measured ratios and phases of v, p1, p2 with markers; the linear model dashed.
    // In the display units: w times 1/T_c, the ratios per mm of spool amplitude.
    struct Output {
        QString name;
        QColor color;
        hs::Gain hs::ResponsePoint::*gain;
        double factor;
        const char* unit;
    };
    const double fw = frequencyFactor();
    const bool physical = m_units && m_units->physical();
    const Output outputs[] = {{QStringLiteral("v"), style::signalColors[0], &hs::ResponsePoint::velocity,
                               velocityRatioFactor(), " [(mm/s)/mm]"},
                              {QStringLiteral("p<sub>1</sub>"), style::signalColors[2], &hs::ResponsePoint::pressure1,
                               pressureRatioFactor(), " [bar/mm]"},
                              {QStringLiteral("p<sub>2</sub>"), style::signalColors[3], &hs::ResponsePoint::pressure2,
                               pressureRatioFactor(), " [bar/mm]"}};
    std::vector<FrequencyCurve> amplitude, phase;
    const std::vector<hs::ResponsePoint> fine = fineLinearResponse(m_result, m_resultLogarithmic);
    for (const Output& o : outputs) {
        // X_1: the fundamental of X (p_1's is |p_1,1|).
        const QString fundamental = o.name.contains(QLatin1String("<sub>"))
                                        ? QString(o.name).replace(QLatin1String("</sub>"), QLatin1String(",1</sub>"))
                                        : o.name + QStringLiteral("<sub>1</sub>");
        FrequencyCurve a{QStringLiteral("|%1| / A").arg(fundamental) +
                             (physical ? QLatin1String(o.unit) : QLatin1String("")),
                         o.color,
                         false,
                         true,
                         true,
                         {}};
        FrequencyCurve p{fundamental, o.color, false, true, true, {}};
        for (const hs::FrequencyPoint& pt : m_result.points) {
            if (pt.status != hs::AdvanceStatus::Ok)
                continue;
            const hs::Gain& g = pt.response.*o.gain;
            a.points.append(QPointF(pt.omega * fw, g.amplitude * o.factor));
            p.points.append(QPointF(pt.omega * fw, g.phase * kDegrees));
        }
        FrequencyCurve la{QStringLiteral("|%1| / A").arg(fundamental) + tr(" linear"), o.color, true, false, false, {}};
        FrequencyCurve lp{p.name + tr(" linear"), o.color, true, false, true, {}};
        for (const hs::ResponsePoint& r : fine) {
            const hs::Gain& g = r.*o.gain;
            if (std::isfinite(g.amplitude)) {
                la.points.append(QPointF(r.omega * fw, g.amplitude * o.factor));
                lp.points.append(QPointF(r.omega * fw, g.phase * kDegrees));
            }
        }
        amplitude.push_back(std::move(a));
        phase.push_back(std::move(p));
        amplitude.push_back(std::move(la));
        phase.push_back(std::move(lp));
    }
    m_amplitude->setCurves(amplitude);
    m_phase->setCurves(phase);
    m_export->setEnabled(!m_result.points.empty());
}

void FrequencyWindow::showNumbers()
{
    // The linear model at the operating point (of the run, or of the current parameters).
    hs::Parameters p = m_base;
    p.input = hs::InputKind::Sine;
    const hs::Linearisation lin = m_result.points.empty() ? hs::linearise(p) : m_result.linear;
    QString html = tr("<b>Linearised model</b>");
    if (!lin.error.empty()) {
        html += QStringLiteral("<br>%1").arg(qs(lin.error).toHtmlEscaped());
    } else {
        const bool physical = m_units && m_units->physical();
        const auto value = [&](double v, hs::PhysicalDim dim) {
            const QString number = QString::number(v * (m_units ? m_units->factor(dim) : 1.0), 'g', 4);
            return physical ? number + QLatin1Char(' ') + qs(hs::physicalUnit(dim)) : number;
        };
        html +=
            tr("<br>at p<sub>1</sub> = %1, p<sub>2</sub> = %2, y = %3, z = %4")
                .arg(value(lin.point.x[0], hs::PhysicalDim::Pressure), value(lin.point.x[1], hs::PhysicalDim::Pressure),
                     value(lin.point.x[2], hs::PhysicalDim::Displacement),
                     value(lin.point.spool, hs::PhysicalDim::SpoolLength));
        html += physical ? tr("<br>eigenvalues [1/s]:") : tr("<br>eigenvalues:");
        for (const std::complex<double>& e : lin.eigenvalues)
            html += QStringLiteral("<br>&nbsp;&nbsp;%1").arg(complexText(e * frequencyFactor()));
        // A spool lag (valve_dynamics) adds its own poles between the command and the spool.
        if (!lin.spoolPoles.empty()) {
            html += tr("<br>valve lag poles:");
            for (const std::complex<double>& e : lin.spoolPoles)
                html += QStringLiteral("<br>&nbsp;&nbsp;%1").arg(complexText(e * frequencyFactor()));
        }
        if (lin.oscillatory)
            html += tr("<br>hydraulic natural frequency w<sub>h</sub> = <b>%1</b><br>damping ratio &zeta; = <b>%2</b>")
                        .arg(frequencyText(lin.naturalFrequency))
                        .arg(std::abs(lin.dampingRatio) < 1e-12 ? 0.0 : lin.dampingRatio, 0, 'g', 4);
        else
            html += tr("<br>no oscillatory pole pair (overdamped)");
        // Where the friction law makes the linear model meaningless (model/linear.hpp).
        if (!lin.frictionNote.empty())
            html += tr("<br><span style='color:#a04000'>Friction: %1</span>").arg(qs(lin.frictionNote).toHtmlEscaped());
    }
    // The measured peak of the velocity ratio, and whether it sits at an end of the range.
    html += tr("<br><br><b>Measured (describing function)</b>");
    const hs::FrequencyPoint* peak = nullptr;
    for (const hs::FrequencyPoint& pt : m_result.points)
        if (pt.status == hs::AdvanceStatus::Ok &&
            (!peak || pt.response.velocity.amplitude > peak->response.velocity.amplitude))
            peak = &pt;
    if (!peak) {
        html += tr("<br>no run yet");
    } else {
        const bool physical = m_units && m_units->physical();
        html += tr("<br>resonance peak of |v<sub>1</sub>| / A = <b>%1</b> at w = <b>%2</b>")
                    .arg(QString::number(peak->response.velocity.amplitude * velocityRatioFactor(), 'g', 4) +
                         (physical ? tr(" (mm/s)/mm") : QString()))
                    .arg(frequencyText(peak->omega));
        if (peak == &m_result.points.front() || peak == &m_result.points.back())
            html += tr("<br>(at an end of the range: widen it to see the peak)");
        html += tr("<br>phase there: %1 deg").arg(peak->response.velocity.phase * kDegrees, 0, 'f', 1);
    }
    html += tr("<br><br><span style='color:gray'>Phases of a zero amplitude (the piston held by stiction) mean "
               "nothing.</span>");
    m_numbers->setText(html);
}

QString FrequencyWindow::frequencyText(double omega) const
{
    // Nondimensional w, or rad/s with the same in Hz.
    if (!m_units || !m_units->physical())
        return QString::number(omega, 'g', 5);
    const double radPerSecond = omega * frequencyFactor();
    return tr("%1 rad/s (%2 Hz)").arg(radPerSecond, 0, 'g', 5).arg(radPerSecond / (2 * std::numbers::pi), 0, 'g', 4);
}

QString FrequencyWindow::numbersText() const
{
    return m_numbers->text();
}

QString FrequencyWindow::message() const
{
    return m_bar.messageText();
}

std::string FrequencyWindow::csvText() const
{
    return hs::frequencyResponseCsv(m_result);
}

QString FrequencyWindow::exportCsv(const QString& path) const
{
    return QString::fromStdString(hs::writeFileAtomically(QFile::encodeName(path).toStdString(), csvText()));
}

void FrequencyWindow::showMessage(const QString& text, bool error)
{
    m_bar.showMessage(text, error);
}

void FrequencyWindow::setRunning(bool running)
{
    m_bar.setRunning(running);
    m_export->setEnabled(!running && !m_result.points.empty());
}

} // namespace hsui
