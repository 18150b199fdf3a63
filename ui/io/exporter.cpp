// Atomic export of CSV, scenario, PNG and SVG (see exporter.hpp).
#include "io/exporter.hpp"

#include "atomic_file.hpp"
#include "csv.hpp"

#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QBuffer>
#include <QFile>
#include <QSvgGenerator>
#include <QWidget>

#include <algorithm>
#include <exception>
#include <vector>
#include <ostream>

namespace hsui {

namespace {

QString qs(const std::string& s)
{
    return QString::fromStdString(s);
}

std::string path8(const QString& path)
{
    return QFile::encodeName(path).toStdString();
}

// A failure message of hs::AtomicFile, as a sentence.
ExportResult failed(const std::string& error)
{
    QString text = qs(error);
    if (!text.isEmpty())
        text[0] = text[0].toUpper();
    return {false, text + QLatin1Char('.')};
}

} // namespace

// Bytes produced by Qt (an encoded image, an SVG) written atomically.
ExportResult writeBytes(const QString& path, const QByteArray& bytes)
{
    if (std::string e = hs::writeFileAtomically(
            path8(path), std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
        !e.empty())
        return failed(e);
    return {true, QStringLiteral("Wrote %1").arg(path)};
}

QString scenarioPathFor(const QString& csvPath)
{
    const QFileInfo info(csvPath);
    return info.dir().filePath(info.completeBaseName() + QStringLiteral(".json"));
}

std::string writeRunFiles(hs::FileSet& files, const QString& csvPath, std::span<const hs::Sample> samples,
                          const hs::Scenario& scenario, const hs::CsvProgress& progress)
{
    hs::AtomicFile* csv = nullptr;
    if (std::string e = files.add(path8(csvPath), csv); !e.empty())
        return e;
    if (!hs::writeCsv(csv->stream(), samples, progress))
        return "the export of " + path8(csvPath) + " was cancelled";
    hs::AtomicFile* json = nullptr;
    if (std::string e = files.add(path8(scenarioPathFor(csvPath)), json); !e.empty())
        return e;
    json->write(hs::serializeScenario(scenario));
    return {};
}

ExportResult exportCsv(const QString& csvPath, std::span<const hs::Sample> samples, const hs::Scenario& scenario,
                       const hs::CsvProgress& progress)
{
    const QString jsonPath = scenarioPathFor(csvPath);
    bool stopped = false;
    const hs::CsvProgress watched = [&](std::size_t done, std::size_t total) {
        stopped = progress && !progress(done, total);
        return !stopped;
    };
    try {
        // The CSV and its scenario are replaced together, or neither is; the FileSet's
        // destructor removes the temporaries of a failed or cancelled export.
        hs::FileSet files;
        if (std::string e = writeRunFiles(files, csvPath, samples, scenario, watched); !e.empty()) {
            ExportResult result = failed(e);
            result.cancelled = stopped;
            if (stopped)
                result.message = QStringLiteral("Export cancelled; %1 was not changed.").arg(csvPath);
            return result;
        }
        if (std::string e = files.commit(); !e.empty())
            return failed(e);
    } catch (const std::exception& e) {
        return failed("cannot write " + path8(csvPath) + ": " + e.what());
    }
    return {true,
            QStringLiteral("Wrote %1 samples to %2 and the scenario to %3").arg(samples.size()).arg(csvPath, jsonPath)};
}

namespace {
int g_renderingToFile = 0;

// Hides the screen-only children of a widget while it is rendered into a file.
class ScreenOnlyHidden {
public:
    explicit ScreenOnlyHidden(QWidget& widget)
    {
        ++g_renderingToFile;
        for (QWidget* child : widget.findChildren<QWidget*>())
            if (child->property(screenOnlyProperty).toBool() && child->isVisible()) {
                child->setVisible(false);
                m_hidden.push_back(child);
            }
    }
    ~ScreenOnlyHidden()
    {
        --g_renderingToFile;
        for (QWidget* child : m_hidden)
            child->setVisible(true);
    }
    ScreenOnlyHidden(const ScreenOnlyHidden&) = delete;
    ScreenOnlyHidden& operator=(const ScreenOnlyHidden&) = delete;

private:
    std::vector<QWidget*> m_hidden;
};
} // namespace

bool renderingToFile()
{
    return g_renderingToFile > 0;
}

ExportResult exportPng(const QString& path, QWidget& widget, double minimumScale)
{
    const qreal dpr = std::max<qreal>(widget.devicePixelRatioF(), minimumScale);
    QImage image((widget.size() * dpr), QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(dpr);
    image.fill(Qt::white);
    {
        const ScreenOnlyHidden hidden(widget);
        QPainter painter(&image);
        widget.render(&painter);
    }
    QByteArray bytes;
    QBuffer buffer(&bytes);
    if (!buffer.open(QIODevice::WriteOnly) || !image.save(&buffer, "PNG"))
        return {false, QStringLiteral("Could not encode the PNG for %1.").arg(path)};
    return writeBytes(path, bytes);
}

ExportResult exportSvg(const QString& path, QWidget& widget)
{
    QByteArray bytes;
    QBuffer buffer(&bytes);
    if (!buffer.open(QIODevice::WriteOnly))
        return {false, QStringLiteral("Could not encode the SVG for %1.").arg(path)};
    {
        QSvgGenerator generator;
        generator.setOutputDevice(&buffer);
        generator.setSize(widget.size());
        generator.setViewBox(QRect(QPoint(0, 0), widget.size()));
        generator.setTitle(QStringLiteral("HydroServo plots"));
        const ScreenOnlyHidden hidden(widget);
        QPainter painter(&generator);
        widget.render(&painter);
    }
    return writeBytes(path, bytes);
}

} // namespace hsui
