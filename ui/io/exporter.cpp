// Atomic export of CSV, scenario, PNG and SVG (see exporter.hpp).
#include "exporter.hpp"

#include "csv.hpp"

#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QWidget>

#include <array>
#include <exception>
#include <ostream>
#include <streambuf>

namespace hsui {

namespace {

// A std::streambuf that writes into a QIODevice through a 64 KiB buffer, so that hs::writeCsv can
// stream a long history straight into the QSaveFile.
class DeviceStreamBuf : public std::streambuf {
public:
    explicit DeviceStreamBuf(QIODevice& device) : m_device(device) { setp(m_buffer.data(), m_buffer.data() + m_buffer.size()); }
    bool failed() const { return m_failed; }

protected:
    int_type overflow(int_type ch) override
    {
        if (!flushBuffer())
            return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }
    int sync() override { return flushBuffer() ? 0 : -1; }

private:
    bool flushBuffer()
    {
        const qint64 n = pptr() - pbase();
        if (n > 0 && m_device.write(pbase(), n) != n)
            m_failed = true;
        setp(m_buffer.data(), m_buffer.data() + m_buffer.size());
        return !m_failed;
    }
    QIODevice& m_device;
    std::array<char, 65536> m_buffer{};
    bool m_failed = false;
};

QString failure(const QString& path, const QString& why)
{
    return QStringLiteral("Could not write %1: %2. Any existing file was left unchanged.").arg(path, why);
}

} // namespace

QString scenarioPathFor(const QString& csvPath)
{
    const QFileInfo info(csvPath);
    return info.dir().filePath(info.completeBaseName() + QStringLiteral(".json"));
}

ExportResult exportCsv(const QString& csvPath, std::span<const hs::Sample> samples, const hs::Scenario& scenario)
{
    const QString jsonPath = scenarioPathFor(csvPath);
    try {
        QSaveFile csv(csvPath);
        if (!csv.open(QIODevice::WriteOnly))
            return {false, failure(csvPath, csv.errorString())};
        {
            DeviceStreamBuf buffer(csv);
            std::ostream out(&buffer);
            hs::writeCsv(out, samples);
            out.flush();
            if (buffer.failed() || !out)
                return {false, failure(csvPath, csv.errorString())};
        }
        QSaveFile json(jsonPath);
        if (!json.open(QIODevice::WriteOnly))
            return {false, failure(jsonPath, json.errorString())};
        const std::string text = hs::serializeScenario(scenario);
        if (json.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()))
            return {false, failure(jsonPath, json.errorString())};
        // Commit the CSV first; the scenario only if the CSV made it.
        if (!csv.commit())
            return {false, failure(csvPath, csv.errorString())};
        if (!json.commit())
            return {false, failure(jsonPath, json.errorString())};
    } catch (const std::exception& e) {
        return {false, failure(csvPath, QString::fromUtf8(e.what()))};
    }
    return {true, QStringLiteral("Wrote %1 samples to %2 and the scenario to %3").arg(samples.size()).arg(csvPath, jsonPath)};
}

ExportResult exportPng(const QString& path, QWidget& widget)
{
    const qreal dpr = widget.devicePixelRatioF();
    QImage image((widget.size() * dpr), QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(dpr);
    image.fill(Qt::white);
    {
        QPainter painter(&image);
        widget.render(&painter);
    }
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return {false, failure(path, file.errorString())};
    if (!image.save(&file, "PNG") || !file.commit())
        return {false, failure(path, file.errorString())};
    return {true, QStringLiteral("Wrote %1").arg(path)};
}

ExportResult exportSvg(const QString& path, QWidget& widget)
{
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return {false, failure(path, file.errorString())};
    {
        QSvgGenerator generator;
        generator.setOutputDevice(&file);
        generator.setSize(widget.size());
        generator.setViewBox(QRect(QPoint(0, 0), widget.size()));
        generator.setTitle(QStringLiteral("HydroServo plots"));
        QPainter painter(&generator);
        widget.render(&painter);
    }
    if (!file.commit())
        return {false, failure(path, file.errorString())};
    return {true, QStringLiteral("Wrote %1").arg(path)};
}

} // namespace hsui
