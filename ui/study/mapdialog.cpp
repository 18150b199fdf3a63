// Study > Regime map (mapdialog.hpp).
#include "study/mapdialog.hpp"

#include "mapfigure.hpp"
#include "qtext.hpp"
#include "study/maprunner.hpp"
#include "study/mapview.hpp"
#include "units/displayunits.hpp"
#include "units/figureunits.hpp"

#include "atomic_file.hpp"
#include "map_table.hpp"
#include "parameters.hpp"
#include "text.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>

namespace hsui {

namespace {

constexpr QSize kExportSize{1200, 900};

// The default axes when the scenario names no map: those of the two map presets.
hs::MapOptions defaultOptions(const hs::Scenario& base)
{
    hs::MapOptions o;
    o.n = 9;
    o.levels = 2;
    const double fc = base.parameters.coulomb;
    if (base.parameters.input == hs::InputKind::Step) {
        o.x = {"feedback_gain", 0.05, 1.2, false};
        o.y = {"stiction", fc, std::max(fc * 3, fc + 0.1), false};
    } else {
        o.x = {"stiction", fc, std::max(fc * 3, fc + 0.1), false};
        o.y = {"omega", 0.05, 2, true};
    }
    return o;
}

QString number(double v)
{
    return qs(hs::formatNumber(v));
}

} // namespace

MapDialog::MapDialog(const DisplayUnits& units, QWidget* parent) : QDialog(parent), m_units(units)
{
    setWindowTitle(tr("Regime map"));
    m_runner = new MapRunner(this);
    buildForm();
    connect(m_runner, &MapRunner::pointsAdded, this, [this](int round, int done, int total) {
        m_bar.showProgress(done, total);
        m_bar.progress->setFormat(
            tr("round %1: %2 of %3 runs (%4 in all)").arg(round).arg(done).arg(total).arg(m_runner->points().size()));
        onPoints();
    });
    connect(m_runner, &MapRunner::overlaysReady, this, &MapDialog::onPoints);
    connect(m_runner, &MapRunner::finished, this, &MapDialog::onFinished);
    connect(m_view, &MapView::hovered, this, &MapDialog::onHover);
    connect(m_view, &MapView::clicked, this, &MapDialog::choosePoint);
    connect(&m_units, &DisplayUnits::changed, this, &MapDialog::onUnitsChanged);
    resize(1180, 660);
}

MapDialog::~MapDialog() = default;

void MapDialog::buildForm()
{
    auto* form = new QVBoxLayout;
    auto* axes = new QGroupBox(tr("Axes"));
    auto* grid = new QGridLayout(axes);
    grid->addWidget(new QLabel(tr("from")), 0, 2);
    grid->addWidget(new QLabel(tr("to")), 0, 3);
    for (int which = 0; which < 2; ++which) {
        AxisRow& row = m_axes[static_cast<std::size_t>(which)];
        row.key = new QComboBox;
        for (const hs::ParamSpec& spec : hs::parameterTable())
            if (!spec.isChoice())
                row.key->addItem(QStringLiteral("%1 (%2)").arg(qs(spec.key), qs(spec.symbol)), qs(spec.key));
        row.key->setToolTip(tr("The parameter along this axis"));
        row.lo = new QLineEdit;
        row.hi = new QLineEdit;
        row.lo->setMaximumWidth(80);
        row.hi->setMaximumWidth(80);
        row.unit = new QLabel;
        row.log = new QCheckBox(tr("log"));
        row.log->setToolTip(tr("Space the points logarithmically (both ends > 0)"));
        const int r = 1 + 2 * which;
        grid->addWidget(new QLabel(which == 0 ? tr("x") : tr("y")), r, 0);
        grid->addWidget(row.key, r, 1, 1, 4);
        grid->addWidget(row.lo, r + 1, 2);
        grid->addWidget(row.hi, r + 1, 3);
        grid->addWidget(row.unit, r + 1, 4);
        grid->addWidget(row.log, r + 1, 1);
        connect(row.key, &QComboBox::currentIndexChanged, this, [this, which] { onKeyChanged(which); });
        for (QLineEdit* e : {row.lo, row.hi})
            connect(e, &QLineEdit::textEdited, this, &MapDialog::updateCommand);
        connect(row.log, &QCheckBox::toggled, this, &MapDialog::updateCommand);
    }
    form->addWidget(axes);

    auto* gridBox = new QGroupBox(tr("Grid and colour"));
    auto* g = new QFormLayout(gridBox);
    m_n = new QSpinBox;
    m_n->setRange(2, 129);
    m_n->setToolTip(tr("Coarse points per axis"));
    m_levels = new QSpinBox;
    m_levels->setRange(0, 8);
    m_levels->setToolTip(tr("Each level halves the cells where the class (or the colour's metric) changes"));
    m_colour = new QComboBox;
    m_colour->addItem(tr("class"), QString());
    for (const hs::MapMetricSpec& m : hs::mapMetricTable())
        m_colour->addItem(qs(m.name), qs(m.name));
    m_colour->setToolTip(tr("Colour the cells by the class or by a metric (the refinement then follows it too)"));
    g->addRow(tr("Coarse points"), m_n);
    g->addRow(tr("Refinement levels"), m_levels);
    g->addRow(tr("Colour"), m_colour);
    connect(m_n, &QSpinBox::valueChanged, this, &MapDialog::updateCommand);
    connect(m_levels, &QSpinBox::valueChanged, this, &MapDialog::updateCommand);
    connect(m_colour, &QComboBox::currentIndexChanged, this, [this] {
        updateCommand();
        onPoints();
    });
    form->addWidget(gridBox);

    auto* buttons = new QHBoxLayout;
    m_bar.run = new QPushButton(tr("Run"));
    m_bar.run->setDefault(true);
    m_bar.cancel = new QPushButton(tr("Cancel"));
    m_bar.cancel->setEnabled(false);
    m_export = new QPushButton(tr("Export"));
    auto* exportMenu = new QMenu(m_export);
    exportMenu->addAction(tr("Picture (PNG)..."), this,
                          [this] { exportWithDialog(tr("PNG image (*.png)"), QStringLiteral("png")); });
    exportMenu->addAction(tr("Picture (SVG)..."), this,
                          [this] { exportWithDialog(tr("SVG image (*.svg)"), QStringLiteral("svg")); });
    exportMenu->addAction(tr("Table (CSV)..."), this,
                          [this] { exportWithDialog(tr("CSV table (*.csv)"), QStringLiteral("csv")); });
    m_export->setMenu(exportMenu);
    m_export->setEnabled(false);
    buttons->addWidget(m_bar.run);
    buttons->addWidget(m_bar.cancel);
    buttons->addWidget(m_export);
    form->addLayout(buttons);
    connect(m_bar.run, &QPushButton::clicked, this, [this] { start(); });
    connect(m_bar.cancel, &QPushButton::clicked, this, &MapDialog::cancel);

    m_bar.progress = new QProgressBar;
    m_bar.progress->setTextVisible(true);
    m_bar.showProgress(0, 1);
    form->addWidget(m_bar.progress);
    m_bar.message = new QLabel;
    m_bar.message->setWordWrap(true);
    m_bar.message->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form->addWidget(m_bar.message);
    auto* hint = new QLabel(tr("Hover a cell for its values; click it to load that point into the main window "
                               "and run it (Edit > Undo takes it back)."));
    hint->setWordWrap(true);
    form->addWidget(hint);
    form->addStretch(1);
    form->addWidget(new QLabel(tr("The same map from the command line:")));
    m_command = new QLineEdit;
    m_command->setReadOnly(true);
    form->addWidget(m_command);

    auto* left = new QWidget;
    left->setLayout(form);
    left->setMaximumWidth(380);
    m_view = new MapView;
    m_hover = new QLabel;
    m_hover->setWordWrap(true);
    m_hover->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* right = new QVBoxLayout;
    right->addWidget(m_view, 1);
    right->addWidget(m_hover);
    auto* top = new QHBoxLayout(this);
    top->addWidget(left);
    top->addLayout(right, 1);
}

void MapDialog::setBaseScenario(const hs::Scenario& base)
{
    // The form is filled for a new scenario (another preset or file: its name or description
    // differ); the same scenario with other parameters keeps what the user set up.
    const bool sameScenario = m_formFilled && base.name == m_base.name && base.description == m_base.description &&
                              base.parameters.input == m_base.parameters.input;
    m_base = base;
    if (sameScenario) {
        updateCommand();
        return;
    }
    m_formFilled = true;
    const hs::MapOptions o = hs::mapOptionsInText(base.description).value_or(defaultOptions(base));
    setAxis(0, o.x);
    setAxis(1, o.y);
    setGrid(o.n, o.levels);
    setColour(QString::fromStdString(o.metric));
    updateCommand();
}

void MapDialog::fillAxisFields(AxisRow& row, double lo, double hi)
{
    const hs::ParamSpec* spec = hs::findParameter(stdString(row.key->currentData().toString()));
    row.shownFactor = spec ? m_units.factor(*spec) : 1.0;
    row.unit->setText(spec ? m_units.unit(*spec) : QString());
    row.lo->setText(formatDisplay(lo * row.shownFactor));
    row.hi->setText(formatDisplay(hi * row.shownFactor));
}

bool MapDialog::setAxis(int which, const hs::MapAxis& axis)
{
    AxisRow& row = m_axes.at(static_cast<std::size_t>(which));
    const int index = row.key->findData(qs(axis.key));
    if (index < 0)
        return false;
    {
        const QSignalBlocker block(row.key);
        row.key->setCurrentIndex(index);
    }
    row.log->setChecked(axis.log);
    fillAxisFields(row, axis.lo, axis.hi);
    updateCommand();
    return true;
}

void MapDialog::setGrid(int n, int levels)
{
    m_n->setValue(n);
    m_levels->setValue(levels);
}

bool MapDialog::setColour(const QString& metric)
{
    const int index = m_colour->findData(metric);
    if (index < 0)
        return false;
    m_colour->setCurrentIndex(index);
    return true;
}

void MapDialog::onKeyChanged(int which)
{
    // A new parameter: its default to its range's end, or three times the default.
    AxisRow& row = m_axes.at(static_cast<std::size_t>(which));
    if (const hs::ParamSpec* spec = hs::findParameter(stdString(row.key->currentData().toString()))) {
        const double value = hs::getValue(m_base.parameters, *spec);
        double lo = std::max(spec->minimum, value > 0 ? value / 2 : spec->minimum);
        double hi = std::min(spec->maximum, value > 0 ? value * 2 : spec->minimum + 1);
        if (!(hi > lo))
            lo = spec->minimum, hi = spec->maximum;
        fillAxisFields(row, lo, hi);
        row.log->setChecked(false);
    }
    updateCommand();
}

void MapDialog::onUnitsChanged()
{
    for (AxisRow& row : m_axes) {
        bool okLo = false, okHi = false;
        const double lo = row.lo->text().toDouble(&okLo) / row.shownFactor;
        const double hi = row.hi->text().toDouble(&okHi) / row.shownFactor;
        const QString loText = row.lo->text(), hiText = row.hi->text();
        fillAxisFields(row, lo, hi);
        if (!okLo)
            row.lo->setText(loText);
        if (!okHi)
            row.hi->setText(hiText);
    }
    onPoints();
}

std::optional<hs::MapOptions> MapDialog::options(QString& error) const
{
    hs::MapOptions o;
    for (int which = 0; which < 2; ++which) {
        const AxisRow& row = m_axes[static_cast<std::size_t>(which)];
        const QString name = which == 0 ? QStringLiteral("x") : QStringLiteral("y");
        bool okLo = false, okHi = false;
        const double lo = row.lo->text().trimmed().toDouble(&okLo), hi = row.hi->text().trimmed().toDouble(&okHi);
        if (!okLo || !okHi || !std::isfinite(lo) || !std::isfinite(hi)) {
            error = tr("The %1 axis: 'from' and 'to' must be numbers (they are '%2' and '%3')")
                        .arg(name, row.lo->text(), row.hi->text());
            return std::nullopt;
        }
        // Through the CLI's reading, so that the messages are the same.
        const std::string text = stdString(row.key->currentData().toString()) + '=' +
                                 hs::formatNumber(lo / row.shownFactor) + ':' + hs::formatNumber(hi / row.shownFactor) +
                                 (row.log->isChecked() ? ":log" : "");
        if (const std::string e = hs::parseMapAxis(text, which == 0 ? o.x : o.y); !e.empty()) {
            error = tr("The %1 axis %2: %3").arg(name, qs(text), qs(e));
            return std::nullopt;
        }
    }
    o.n = m_n->value();
    o.levels = m_levels->value();
    o.metric = stdString(m_colour->currentData().toString());
    if (const std::string e = hs::checkMapOptions(o); !e.empty()) {
        error = qs(e);
        return std::nullopt;
    }
    return o;
}

QString MapDialog::commandLine() const
{
    QString error;
    const std::optional<hs::MapOptions> o = options(error);
    if (!o)
        return tr("(%1)").arg(error);
    const auto axis = [](const hs::MapAxis& a) {
        return qs(a.key) + QLatin1Char('=') + number(a.lo) + QLatin1Char(':') + number(a.hi) +
               (a.log ? QStringLiteral(":log") : QString());
    };
    QString text = QStringLiteral("hydroservo-cli map --scenario SCENARIO.json --x %1 --y %2 --n %3 --refine %4")
                       .arg(axis(o->x), axis(o->y))
                       .arg(o->n)
                       .arg(o->levels);
    if (!o->metric.empty())
        text += QStringLiteral(" --metric ") + qs(o->metric);
    return text + QStringLiteral(" --csv map.csv --png map.png");
}

void MapDialog::updateCommand()
{
    m_command->setText(commandLine());
    m_command->setCursorPosition(0);
}

QString MapDialog::start()
{
    QString error;
    const std::optional<hs::MapOptions> o = options(error);
    if (!o) {
        showMessage(error, true);
        return error;
    }
    if (!m_runner->start(m_base, *o)) {
        const QString why = m_runner->busy() ? tr("A map is running: cancel it first") : m_runner->error();
        showMessage(why, true);
        return why;
    }
    const int finest = hs::finestPoints(*o);
    showMessage(tr("Running a %1 x %2 map (finest grid %3 x %3)...").arg(o->n).arg(o->n).arg(finest), false);
    m_bar.progress->setRange(0, 0);
    m_hover->clear();
    setRunning(true);
    onPoints();
    return {};
}

void MapDialog::cancel()
{
    m_runner->cancel();
}

QString MapDialog::message() const
{
    return m_bar.messageText();
}

void MapDialog::setRunning(bool running)
{
    m_bar.setRunning(running);
    m_export->setEnabled(!running && !m_runner->points().empty());
    for (AxisRow& row : m_axes)
        for (QWidget* w : std::initializer_list<QWidget*>{row.key, row.lo, row.hi, row.log})
            w->setEnabled(!running);
    m_n->setEnabled(!running);
    m_levels->setEnabled(!running);
}

void MapDialog::showMessage(const QString& text, bool error)
{
    m_messageIsError = error;
    m_bar.showMessage(text, error, QStringLiteral("#b00020"));
}

MapFigure MapDialog::figure() const
{
    MapFigure f;
    f.title = qs(m_base.name.empty() ? std::string("Regime map") : m_base.name);
    f.options = m_runner->options();
    f.points = m_runner->points();
    f.metric = stdString(m_colour->currentData().toString());
    f.overlays = m_runner->overlays();
    f.units = figureUnits(m_units);
    const int finest = hs::finestPoints(f.options);
    f.subtitle = tr("%1 runs on a %2 x %2 grid (%3 coarse points per axis, %4 refinement levels)")
                     .arg(f.points.size())
                     .arg(finest)
                     .arg(f.options.n)
                     .arg(f.options.levels);
    return f;
}

void MapDialog::onPoints()
{
    if (m_runner->points().empty() && !m_runner->busy() && m_runner->result().points.empty()) {
        m_view->setFigure(MapFigure{});
        return;
    }
    m_view->setFigure(figure());
}

void MapDialog::onFinished()
{
    setRunning(false);
    onPoints();
    const hs::MapResult& r = m_runner->result();
    m_bar.showProgress(1, 1);
    m_bar.progress->setFormat(QString());
    if (!r.error.empty()) {
        showMessage(qs(r.error), true);
        return;
    }
    const int finest = hs::finestPoints(m_runner->options());
    std::size_t problems = 0;
    for (const hs::MapPoint& p : r.points)
        problems += p.value.status == hs::RunStatus::Ok ? 0 : 1;
    QString text = tr("%1: %2 runs of the %3 x %3 finest grid (%4 %).")
                       .arg(r.cancelled ? tr("Cancelled") : tr("Done"))
                       .arg(r.points.size())
                       .arg(finest)
                       .arg(100.0 * double(r.points.size()) / (double(finest) * finest), 0, 'f', 1);
    if (problems > 0)
        text += tr(" %1 point(s) refused, failed or cancelled (grey; hover one for why).").arg(problems);
    showMessage(text, false);
}

void MapDialog::onHover(int index)
{
    const std::vector<hs::MapPoint>& points = m_runner->points();
    if (index < 0 || static_cast<std::size_t>(index) >= points.size()) {
        m_hover->clear();
        return;
    }
    m_hover->setText(describeMapPoint(m_view->figure(), points[static_cast<std::size_t>(index)])
                         .replace(QLatin1Char('\n'), QStringLiteral(";  ")));
}

void MapDialog::choosePoint(int index)
{
    const std::vector<hs::MapPoint>& points = m_runner->points();
    if (index < 0 || static_cast<std::size_t>(index) >= points.size())
        return;
    const hs::MapPoint& p = points[static_cast<std::size_t>(index)];
    const hs::MapOptions& o = m_runner->options();
    const hs::BatchCase c = hs::mapCase(m_runner->base(), o, p.x, p.y);
    if (!c.error.empty()) {
        showMessage(tr("That point cannot run: %1").arg(qs(c.error)), true);
        return;
    }
    const MapAxisView xv = mapAxisView(o.x, figureUnits(m_units)), yv = mapAxisView(o.y, figureUnits(m_units));
    const QString what =
        tr("Map point %1 = %2, %3 = %4")
            .arg(qs(o.x.key), formatDisplay(p.x * xv.factor), qs(o.y.key), formatDisplay(p.y * yv.factor));
    emit pointChosen(c.scenario, what);
    showMessage(tr("%1 loaded into the main window (%2).").arg(what, qs(hs::regimeName(p.value.regime))), false);
}

QString MapDialog::exportTo(const QString& path)
{
    if (m_runner->busy() || m_runner->points().empty()) {
        const QString why = tr("Nothing to export yet: run a map first");
        showMessage(why, true);
        return why;
    }
    const QString suffix = path.section(QLatin1Char('.'), -1).toLower();
    std::string error;
    if (suffix == QLatin1String("png") || suffix == QLatin1String("svg")) {
        error = saveMap(figure(), kExportSize, suffix == QLatin1String("png") ? FigureFormat::Png : FigureFormat::Svg,
                        path);
    } else if (suffix == QLatin1String("csv")) {
        error = hs::writeFileAtomically(stdString(path), hs::mapCsv(m_runner->options(), m_runner->points()));
    } else {
        const QString why = tr("%1: choose a name ending in .png, .svg or .csv").arg(path);
        showMessage(why, true);
        return why;
    }
    if (!error.empty()) {
        showMessage(qs(error), true);
        return qs(error);
    }
    showMessage(tr("Map written to %1").arg(path), false);
    return {};
}

void MapDialog::exportWithDialog(const QString& filter, const QString& suffix)
{
    QString path = QFileDialog::getSaveFileName(this, tr("Export map"), QStringLiteral("map.") + suffix, filter);
    if (path.isEmpty())
        return;
    if (!path.contains(QLatin1Char('.')))
        path += QLatin1Char('.') + suffix;
    exportTo(path);
}

} // namespace hsui
