// A painting encoded as PNG, SVG or PDF, and drawn into an image (figurerenderer.hpp): the one
// encoder of figures, slides and animation frames.
#include "figurerenderer.hpp"

#include "figurestyle.hpp"

#include "atomic_file.hpp"

#include <QBuffer>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSvgGenerator>

#include <cmath>

namespace hsui {

QImage renderPainting(QSize size, const std::function<void(QPainter&)>& paint)
{
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    if (image.isNull())
        return image;
    image.fill(style::background);
    QPainter painter(&image);
    paint(painter);
    painter.end();
    return image;
}

QByteArray encodePainting(QSize size, FigureFormat format, double dpi, const QString& title, const QString& description,
                          const std::function<void(QPainter&)>& paint)
{
    QByteArray bytes;
    QBuffer buffer(&bytes);
    if (size.isEmpty() || !(dpi > 0) || !buffer.open(QIODevice::WriteOnly))
        return {};
    if (format == FigureFormat::Png) {
        QImage image = renderPainting(size, paint);
        if (image.isNull())
            return {};
        const int dotsPerMetre = static_cast<int>(std::lround(dpi / 0.0254));
        image.setDotsPerMeterX(dotsPerMetre);
        image.setDotsPerMeterY(dotsPerMetre);
        if (!image.save(&buffer, "PNG"))
            return {};
        return bytes;
    }
    QPainter painter;
    if (format == FigureFormat::Svg) {
        QSvgGenerator svg;
        svg.setOutputDevice(&buffer);
        svg.setSize(size);
        svg.setViewBox(QRect(QPoint(0, 0), size));
        svg.setResolution(static_cast<int>(std::lround(dpi)));
        svg.setTitle(title);
        svg.setDescription(description);
        if (!painter.begin(&svg))
            return {};
        paint(painter);
        painter.end();
        return bytes;
    }
    // PDF: one page of the size at the resolution, no margins; the painting scaled onto it.
    QPdfWriter pdf(&buffer);
    pdf.setTitle(title);
    pdf.setCreator(QStringLiteral("HydroServo"));
    pdf.setResolution(static_cast<int>(std::lround(dpi)));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    // In millimetres: a size in points would be rounded to whole points.
    if (!pdf.setPageSize(QPageSize(QSizeF(size.width() * 25.4 / dpi, size.height() * 25.4 / dpi), QPageSize::Millimeter,
                                   QString(), QPageSize::ExactMatch)))
        return {};
    if (!painter.begin(&pdf))
        return {};
    painter.scale(pdf.width() / static_cast<double>(size.width()), pdf.height() / static_cast<double>(size.height()));
    paint(painter);
    painter.end();
    return bytes;
}

std::string savePainting(QSize size, FigureFormat format, double dpi, const QString& title, const QString& description,
                         const std::function<void(QPainter&)>& paint, const QString& path, std::string_view what)
{
    const QByteArray bytes = encodePainting(size, format, dpi, title, description, paint);
    if (bytes.isEmpty())
        return "cannot encode " + std::string(what) + " for " + path.toStdString();
    return hs::writeFileAtomically(path.toStdString(),
                                   std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
}

} // namespace hsui
