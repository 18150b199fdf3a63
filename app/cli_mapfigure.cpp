// The picture of `hydroservo-cli map --png` (cli_commands.hpp MapPicture), in hydroservo-figures:
// render/mapfigure.hpp draws it, in nondimensional units or, with --physical, in those of the
// scenario's physical base.
#include "cli_commands.hpp"

#include "mapfigure.hpp"

#include "units.hpp"

namespace hs::cli {

std::optional<std::string> encodeMapPng(const MapPicture& picture, std::string& error)
{
    hsui::MapFigure figure;
    figure.title = QString::fromStdString(picture.title);
    const int finest = finestPoints(picture.options);
    figure.subtitle =
        QString::fromStdString(std::to_string(picture.map.points.size()) + " runs on a " + std::to_string(finest) +
                               " x " + std::to_string(finest) + " grid (" + std::to_string(picture.options.n) +
                               " coarse points per axis, " + std::to_string(picture.options.levels) +
                               " refinement levels)" + (picture.metric.empty() ? "" : "; colour: " + picture.metric));
    figure.options = picture.options;
    figure.points = picture.map.points;
    figure.metric = picture.metric;
    figure.overlays = picture.overlays;
    if (picture.physical) {
        const Scales scales = computeScales(picture.base.base());
        figure.units.factorOf = [scales](PhysicalDim dim) { return scales.factor(dim); };
        figure.units.unitOf = [](PhysicalDim dim) {
            return dim == PhysicalDim::None ? QString() : QString::fromUtf8(physicalUnit(dim).data());
        };
    }
    const QByteArray bytes = hsui::encodeMap(figure, QSize(picture.width, picture.height), hsui::FigureFormat::Png);
    if (bytes.isEmpty()) {
        error = "cannot encode a " + std::to_string(picture.width) + "x" + std::to_string(picture.height) + " PNG";
        return std::nullopt;
    }
    return std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

} // namespace hs::cli
