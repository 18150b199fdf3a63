// The slide export dialog (see slidedialog.hpp).
#include "io/slidedialog.hpp"

#include "units/displayunits.hpp"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSettings>
#include <QStandardItemModel>
#include <QVBoxLayout>

#include <algorithm>

namespace hsui {

namespace {

QDoubleSpinBox* spin(QWidget* parent, double lo, double hi, double value, int decimals, const QString& suffix = {})
{
    auto* box = new QDoubleSpinBox(parent);
    box->setRange(lo, hi);
    box->setDecimals(decimals);
    box->setValue(value);
    box->setSuffix(suffix);
    box->setKeyboardTracking(false);
    return box;
}

// The names shown for the views, in the order of slideViewNames.
QString viewLabel(const std::string& name)
{
    if (name == "servo")
        return QObject::tr("Animated servo");
    if (name == "friction")
        return QObject::tr("Friction (F_f, F_d against f_s)");
    if (name == "fv")
        return QObject::tr("F_f against v (with the law)");
    if (name == "phase")
        return QObject::tr("Phase portrait (v against y)");
    return QString::fromStdString(name);
}

} // namespace

SlideDialog::SlideDialog(Kind kind, const DisplayUnits& units, QWidget* parent)
    : QDialog(parent), m_kind(kind), m_units(units)
{
    setWindowTitle(kind == Kind::Figure ? tr("Export figure") : tr("Export animation"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    m_title = new QLineEdit(this);
    form->addRow(tr("Title"), m_title);
    m_caption = new QPlainTextEdit(this);
    m_caption->setFixedHeight(m_caption->fontMetrics().lineSpacing() * 3 + 12);
    m_caption->setToolTip(tr("Under the plots; by default the parameters that differ from the preset"));
    form->addRow(tr("Caption"), m_caption);
    layout->addLayout(form);

    // Views.
    auto* views = new QGroupBox(tr("Views"), this);
    auto* viewGrid = new QGridLayout(views);
    for (std::size_t i = 0; i < slideViewNames.size(); ++i) {
        auto* box = new QCheckBox(viewLabel(slideViewNames[i]), views);
        const std::string& name = slideViewNames[i];
        box->setChecked(name == "servo" ? kind == Kind::Animation
                                        : std::find(defaultPanelKeys.begin(), defaultPanelKeys.end(), name) !=
                                              defaultPanelKeys.end());
        viewGrid->addWidget(box, static_cast<int>(i) / 3, static_cast<int>(i) % 3);
        m_views.push_back(box);
        connect(box, &QCheckBox::toggled, this, &SlideDialog::updateEnabled);
    }
    layout->addWidget(views);

    // Range.
    auto* range = new QGroupBox(tr("Time range"), this);
    auto* rangeGrid = new QGridLayout(range);
    m_window = new QRadioButton(tr("The window shown"), range);
    m_cycles = new QRadioButton(tr("The last"), range);
    m_between = new QRadioButton(tr("From"), range);
    m_window->setChecked(true);
    m_cycleCount = spin(range, 0.1, 1e6, 3, 1, tr(" input cycles"));
    const QString timeSuffix = QLatin1Char(' ') + units.timeUnit();
    m_from = spin(range, -1e9, 1e9, 0, 4, timeSuffix);
    m_to = spin(range, -1e9, 1e9, 100 * units.timeFactor(), 4, timeSuffix);
    rangeGrid->addWidget(m_window, 0, 0, 1, 4);
    rangeGrid->addWidget(m_cycles, 1, 0);
    rangeGrid->addWidget(m_cycleCount, 1, 1);
    rangeGrid->addWidget(m_between, 2, 0);
    rangeGrid->addWidget(m_from, 2, 1);
    rangeGrid->addWidget(new QLabel(tr("to"), range), 2, 2);
    rangeGrid->addWidget(m_to, 2, 3);
    auto* group = new QButtonGroup(this);
    for (QRadioButton* b : {m_window, m_cycles, m_between})
        group->addButton(b);
    connect(group, &QButtonGroup::buttonToggled, this, &SlideDialog::updateEnabled);
    layout->addWidget(range);

    // Size and format.
    auto* output = new QGroupBox(tr("Output"), this);
    auto* out = new QFormLayout(output);
    auto* sizeRow = new QHBoxLayout;
    const bool animation = kind == Kind::Animation;
    m_width = spin(output, 0, 100000, animation ? 1280 : 1600, 1);
    m_height = spin(output, 0, 100000, animation ? 720 : 1000, 1);
    m_sizeUnit = new QComboBox(output);
    m_sizeUnit->addItems({tr("pixels"), tr("cm")});
    m_dpi = spin(output, 0, 100000, 96, 0, tr(" DPI"));
    sizeRow->addWidget(m_width);
    sizeRow->addWidget(new QLabel(QStringLiteral("x"), output));
    sizeRow->addWidget(m_height);
    sizeRow->addWidget(m_sizeUnit);
    sizeRow->addWidget(m_dpi);
    out->addRow(tr("Size"), sizeRow);
    connect(m_sizeUnit, &QComboBox::currentIndexChanged, this, [this](int index) {
        // Keep the page: convert the numbers between pixels and cm at the DPI.
        const double f = m_dpi->value() > 0 ? m_dpi->value() / 2.54 : 1.0;
        const double k = index == 1 ? 1.0 / f : f;
        m_width->setValue(m_width->value() * k);
        m_height->setValue(m_height->value() * k);
        updateEnabled();
    });
    m_format = new QComboBox(output);
    if (animation) {
        m_format->addItems({tr("PNG sequence (frame_00000.png ...)"), tr("MP4 (H.264)"), tr("GIF")});
        m_fps = spin(output, 0, 1000, 30, 1, tr(" frames/s"));
        m_speed = spin(output, 0, 1e9, 1, 4, QStringLiteral(" %1 / s").arg(units.timeUnit()));
        m_speed->setToolTip(tr("Simulated time per second of video"));
        connect(m_speed, &QDoubleSpinBox::valueChanged, this, [this] { m_speedTouched = true; });
        out->addRow(tr("Format"), m_format);
        out->addRow(tr("Frame rate"), m_fps);
        out->addRow(tr("Speed"), m_speed);
        if (ffmpegPath().isEmpty()) {
            // MP4 and GIF are made by ffmpeg, an optional tool: say so and keep the PNG sequence.
            auto* model = qobject_cast<QStandardItemModel*>(m_format->model());
            for (int row : {1, 2})
                model->item(row)->setEnabled(false);
            m_ffmpegNote = new QLabel(QString::fromLatin1(ffmpegMissingMessage) + QLatin1Char('.'), output);
            m_ffmpegNote->setWordWrap(true);
            m_ffmpegNote->setMinimumHeight(m_ffmpegNote->fontMetrics().lineSpacing() * 2 + 4);
            out->addRow(m_ffmpegNote); // the whole width: two lines, never cut
        }
    } else {
        m_format->addItems({tr("PNG"), tr("SVG (vectors)"), tr("PDF (vectors)")});
        out->addRow(tr("Format"), m_format);
    }
    layout->addWidget(output);

    m_problem = new QLabel(this);
    m_problem->setWordWrap(true);
    m_problem->setStyleSheet(QStringLiteral("color: #b00000"));
    layout->addWidget(m_problem);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Export..."));
    connect(buttons, &QDialogButtonBox::accepted, this, &SlideDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);
    updateEnabled();
}

void SlideDialog::setDefaults(const QString& title, const QString& caption)
{
    m_title->setText(title);
    m_caption->setPlainText(caption);
}

void SlideDialog::setRange(double t0, double t1)
{
    m_from->setValue(t0 * m_units.timeFactor());
    m_to->setValue(t1 * m_units.timeFactor());
    m_between->setChecked(true);
    updateEnabled();
}

void SlideDialog::suggestSpeed(double length)
{
    if (m_speed && !m_speedTouched && length > 0) {
        m_speed->setValue(length / 10.0 * m_units.timeFactor());
        m_speedTouched = false;
    }
}

void SlideDialog::updateEnabled()
{
    m_cycleCount->setEnabled(m_cycles->isChecked());
    m_from->setEnabled(m_between->isChecked());
    m_to->setEnabled(m_between->isChecked());
    m_dpi->setEnabled(m_sizeUnit->currentIndex() == 1 || (m_kind == Kind::Figure && m_format->currentIndex() == 2));
    m_problem->clear();
}

SlideChoice SlideDialog::choice() const
{
    SlideChoice c;
    c.title = m_title->text();
    c.caption = m_caption->toPlainText();
    QStringList names;
    for (std::size_t i = 0; i < m_views.size(); ++i)
        if (m_views[i]->isChecked())
            names << QString::fromStdString(slideViewNames[i]);
    std::string error;
    if (const std::optional<SlideViews> v = parseViews(names.join(QLatin1Char(',')), error))
        c.views = *v;
    else
        c.views = {false, {}, {}};
    c.range.kind = m_window->isChecked()   ? RangeKind::Window
                   : m_cycles->isChecked() ? RangeKind::LastCycles
                                           : RangeKind::Between;
    c.range.cycles = m_cycleCount->value();
    c.range.from = m_from->value() / m_units.timeFactor();
    c.range.to = m_to->value() / m_units.timeFactor();
    c.dpi = m_dpi->value();
    const bool cm = m_sizeUnit->currentIndex() == 1;
    if (const std::optional<QSize> size = pixelsOf(m_width->value(), m_height->value(), cm, c.dpi, error))
        c.size = *size;
    else
        c.size = {};
    const int format = m_format->currentIndex();
    c.format = format == 1 ? FigureFormat::Svg : format == 2 ? FigureFormat::Pdf : FigureFormat::Png;
    c.animation = format == 1   ? AnimationFormat::Mp4
                  : format == 2 ? AnimationFormat::Gif
                                : AnimationFormat::PngSequence;
    if (m_fps) {
        c.fps = m_fps->value();
        c.speed = m_speed->value() / m_units.timeFactor();
    }
    return c;
}

QString SlideDialog::problem() const
{
    std::string error;
    const bool cm = m_sizeUnit->currentIndex() == 1;
    if (!pixelsOf(m_width->value(), m_height->value(), cm, m_dpi->value(), error))
        return QString::fromStdString(error);
    const SlideChoice c = choice();
    if (c.views.empty())
        return tr("No view chosen: tick the animated servo or at least one plot.");
    if (m_kind == Kind::Animation) {
        if (!(c.fps >= minAnimationFps && c.fps <= maxAnimationFps))
            return tr("Frame rate %1: expected %2 to %3 frames/s.")
                .arg(c.fps)
                .arg(minAnimationFps)
                .arg(maxAnimationFps);
        if (!(c.speed > 0))
            return tr("Speed 0: expected the simulated time per second of video, > 0.");
        if (c.animation != AnimationFormat::PngSequence && ffmpegPath().isEmpty())
            return QString::fromLatin1(ffmpegMissingMessage) + QLatin1Char('.');
    }
    if (c.range.kind == RangeKind::Between && !(c.range.to > c.range.from))
        return tr("From %1 to %2: the end must be after the start.").arg(m_from->value()).arg(m_to->value());
    return {};
}

void SlideDialog::accept()
{
    const QString why = problem();
    if (!why.isEmpty()) {
        m_problem->setText(why);
        return;
    }
    if (m_remember)
        store();
    QDialog::accept();
}

void SlideDialog::setRemember(bool on)
{
    m_remember = on;
    if (on)
        restore();
}

QString SlideDialog::settingsGroup() const
{
    return m_kind == Kind::Figure ? QStringLiteral("exportFigure") : QStringLiteral("exportAnimation");
}

void SlideDialog::store() const
{
    QSettings settings;
    settings.beginGroup(settingsGroup());
    QStringList views;
    for (std::size_t i = 0; i < m_views.size(); ++i)
        if (m_views[i]->isChecked())
            views << QString::fromStdString(slideViewNames[i]);
    settings.setValue(QStringLiteral("views"), views.join(QLatin1Char(',')));
    settings.setValue(QStringLiteral("range"),
                      m_cycles->isChecked() ? QStringLiteral("cycles") : QStringLiteral("window"));
    settings.setValue(QStringLiteral("cycles"), m_cycleCount->value());
    settings.setValue(QStringLiteral("width"), m_width->value());
    settings.setValue(QStringLiteral("height"), m_height->value());
    settings.setValue(QStringLiteral("sizeUnit"), m_sizeUnit->currentIndex());
    settings.setValue(QStringLiteral("dpi"), m_dpi->value());
    settings.setValue(QStringLiteral("format"), m_format->currentIndex());
    if (m_fps)
        settings.setValue(QStringLiteral("fps"), m_fps->value());
    if (m_speed && m_speedTouched)
        settings.setValue(QStringLiteral("speed"), m_speed->value());
}

void SlideDialog::restore()
{
    QSettings settings;
    settings.beginGroup(settingsGroup());
    if (!settings.contains(QStringLiteral("views")))
        return;
    // Each value is taken only when the widget accepts it (a spin box clamps, an index is checked).
    const QStringList views =
        settings.value(QStringLiteral("views")).toString().split(QLatin1Char(','), Qt::SkipEmptyParts);
    if (!views.isEmpty())
        for (std::size_t i = 0; i < m_views.size(); ++i)
            m_views[i]->setChecked(views.contains(QString::fromStdString(slideViewNames[i])));
    if (settings.value(QStringLiteral("range")).toString() == QLatin1String("cycles"))
        m_cycles->setChecked(true);
    m_cycleCount->setValue(settings.value(QStringLiteral("cycles"), m_cycleCount->value()).toDouble());
    const int unit = settings.value(QStringLiteral("sizeUnit"), 0).toInt();
    if (unit >= 0 && unit < m_sizeUnit->count()) {
        const QSignalBlocker block(m_sizeUnit); // the stored numbers are already in that unit
        m_sizeUnit->setCurrentIndex(unit);
    }
    m_width->setValue(settings.value(QStringLiteral("width"), m_width->value()).toDouble());
    m_height->setValue(settings.value(QStringLiteral("height"), m_height->value()).toDouble());
    m_dpi->setValue(settings.value(QStringLiteral("dpi"), m_dpi->value()).toDouble());
    const int format = settings.value(QStringLiteral("format"), 0).toInt();
    const auto* model = qobject_cast<const QStandardItemModel*>(m_format->model());
    if (format >= 0 && format < m_format->count() && (!model || model->item(format)->isEnabled()))
        m_format->setCurrentIndex(format);
    if (m_fps)
        m_fps->setValue(settings.value(QStringLiteral("fps"), m_fps->value()).toDouble());
    if (m_speed && settings.contains(QStringLiteral("speed"))) {
        m_speed->setValue(settings.value(QStringLiteral("speed")).toDouble());
        m_speedTouched = true;
    }
    updateEnabled();
}

} // namespace hsui
