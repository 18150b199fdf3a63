// A measured record (hs::Measurement) drawn in the four live plots: small markers of a colour of
// its own (never a signal's, the live run's or the reference's dashes), and on demand the
// residuals (model - measured) as a thin line in the same plot and units. Both are decimated per
// pixel column (render/decimate.hpp digestRecord) when the window, the width, the units or the
// data changed, so a record of a million rows costs a frame no more than its plot width. A legend
// entry "measured (file)" joins the legend above the plots.
#pragma once

#include "measurement.hpp"
#include "plot/staticlayer.hpp"

#include <QPointer>

#include <array>
#include <memory>
#include <vector>

class QLineSeries;
class QScatterSeries;

namespace hsui {

class MeasurementOverlay : public StaticLayer {
    Q_OBJECT
public:
    MeasurementOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);
    ~MeasurementOverlay() override;

    // The record to draw (none: nothing drawn); the residuals per signal (model - measured at the
    // record's times, NaN where not compared), drawn while showResiduals is on.
    void setMeasurement(std::shared_ptr<const hs::Measurement> measurement);
    // (The owner keeps them alive while they are set.)
    void setResiduals(const std::array<std::vector<double>, hs::measuredCount>* residuals);
    void setShowResiduals(bool on);
    bool showResiduals() const { return m_showResiduals; }

    void update(double t0, double t1, int columns, bool overlayPressures) override;
    Range extendRange(int plot, Range live) const override;
    QString legendHtml() const override;

    // The points on show in a plot (display units), for the tests.
    QList<QPointF> measuredPoints(int plot) const;
    QList<QPointF> residualPoints(int plot) const;
    static const QColor& color();

protected:
    QPen pen(std::size_t run, int plot, bool overlaid) const override;

private:
    void attachAll(bool overlayPressures);

    std::shared_ptr<const hs::Measurement> m_measurement;
    const std::array<std::vector<double>, hs::measuredCount>* m_residuals = nullptr;
    bool m_showResiduals = false;
    // Owned by the chart that shows them (QChart::addSeries), which may go first.
    std::array<QPointer<QScatterSeries>, PlotPanel::plotCount> m_markers{};
    std::array<QPointer<QLineSeries>, PlotPanel::plotCount> m_residualLines{};
    std::array<Range, PlotPanel::plotCount> m_ranges{};
};

} // namespace hsui
