// The fit dialog's plots (fitdialog.hpp): per matched signal, the fitted run (a line) over the
// measured points (dots) and the start run (dashed), or the residuals model - measured at the
// record's own times (FitResult::comparison) about a zero line with +-1 noise band of the
// record (FitResult::diagnostics). In the dialog's units: t in s and the signal in mm, mm/s or
// bar when Physical units is on, nondimensional otherwise.
//
// Zoom: drag a rectangle (a rubber band) to zoom in on it, the wheel zooms the time axis about
// the mouse (and the value axis with Shift), a double click or resetZoom() shows everything.
// The time window is shared: every plot of the dialog follows the one zoomed (timeWindowChanged).
// paintTo() draws the same picture into any painter, for the report (fitreport.hpp).
#pragma once

#include "measurement.hpp"
#include "signals.hpp"

#include <QString>
#include <QWidget>

#include <optional>
#include <utility>
#include <vector>

class QRubberBand;

namespace hsui {

class FitPlot : public QWidget {
    Q_OBJECT
public:
    enum class Kind { Overlay, Residual };
    explicit FitPlot(QWidget* parent = nullptr, Kind kind = Kind::Overlay);
    void show(const hs::Measurement* m, hs::Measured signal, const std::vector<hs::Sample>* fitted,
              const std::vector<hs::Sample>* start);
    // The residual kind: model - measured per row of the record (NaN where not compared), and the
    // record's noise deviation (0: no band).
    void setResiduals(const std::vector<double>* residuals, double noise);
    // Display = nondimensional x factor; the units' names for the axis text.
    void setUnits(double timeFactor, double valueFactor, const QString& timeUnit, const QString& valueUnit);
    Kind kind() const { return m_kind; }
    QSize sizeHint() const override { return {520, m_kind == Kind::Overlay ? 240 : 130}; }
    int pointsDrawn() const { return m_points; }
    int lineVertices() const { return m_vertices; }

    // The window shown, nondimensional (nullopt: all of it).
    std::optional<std::pair<double, double>> timeWindow() const { return m_timeWindow; }
    std::optional<std::pair<double, double>> valueWindow() const { return m_valueWindow; }
    void setTimeWindow(std::optional<std::pair<double, double>> window);
    void zoomTo(std::pair<double, double> time, std::optional<std::pair<double, double>> value);
    void resetZoom();
    bool zoomed() const { return m_timeWindow || m_valueWindow; }
    // Zoom the time axis by `factor` (< 1: in) about the time at x (in widget pixels).
    void zoomTimeAbout(double x, double factor);
    // The plot area in widget pixels, and the time at a pixel column (for tests and the mouse).
    QRectF plotArea(const QRectF& rect) const;
    double timeAt(double x) const;

    void paintTo(QPainter& p, const QRectF& rect);

signals:
    void timeWindowChanged(std::optional<std::pair<double, double>> window);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;

private:
    struct Extent {
        double t0 = 0, t1 = 1, lo = 0, hi = 1;
    };
    Extent fullExtent() const;
    Extent shownExtent() const;

    Kind m_kind;
    const hs::Measurement* m_measurement = nullptr;
    hs::Measured m_signal = hs::Measured::Y;
    const std::vector<hs::Sample>* m_fitted = nullptr;
    const std::vector<hs::Sample>* m_start = nullptr;
    const std::vector<double>* m_residuals = nullptr;
    double m_noise = 0;
    double m_timeFactor = 1, m_valueFactor = 1;
    QString m_timeUnit, m_valueUnit;
    std::optional<std::pair<double, double>> m_timeWindow, m_valueWindow;
    int m_points = 0;
    int m_vertices = 0;
    QRubberBand* m_band = nullptr;
    QPoint m_pressed;
};

} // namespace hsui
