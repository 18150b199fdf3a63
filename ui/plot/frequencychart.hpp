// A frequency-response plot: curves against the input frequency w on a logarithmic (or linear)
// axis, measured points as lines with markers and the linearised model as dashed lines, a legend
// at the top. The frequency window uses two: amplitude ratios, and phases in degrees.
#pragma once

#include <QChartView>
#include <QColor>
#include <QList>
#include <QPointF>
#include <QString>

#include <vector>

class QAbstractAxis;

namespace hsui {

struct FrequencyCurve {
    QString name;
    QColor color;
    bool dashed = false;   // the linear model
    bool markers = false;  // measured points
    bool fitsAxis = true;  // false: drawn, clipped, but not setting the value range
    QList<QPointF> points; // (w, value)
};

class FrequencyChart : public QChartView {
    Q_OBJECT
public:
    explicit FrequencyChart(QWidget* parent = nullptr);

    void setAxisTitles(const QString& frequency, const QString& value);
    void setLogarithmic(bool on);
    // Replace every curve (one replace() per series) and fit the axes to them.
    void setCurves(const std::vector<FrequencyCurve>& curves);
    int curveCount() const;
    QList<QPointF> curvePoints(int index) const;
    QString curveName(int index) const;

private:
    void rebuildFrequencyAxis();

    QAbstractAxis* m_frequencyAxis = nullptr;
    QAbstractAxis* m_valueAxis = nullptr;
    QString m_frequencyTitle;
    bool m_log = true;
};

} // namespace hsui
