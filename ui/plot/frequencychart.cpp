// A frequency-response plot (see frequencychart.hpp).
#include "plot/frequencychart.hpp"

#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hsui {

FrequencyChart::FrequencyChart(QWidget* parent) : QChartView(parent)
{
    auto* chart = new QChart();
    chart->legend()->setAlignment(Qt::AlignTop);
    chart->setMargins(QMargins(4, 4, 4, 4));
    m_valueAxis = new QValueAxis(chart);
    chart->addAxis(m_valueAxis, Qt::AlignLeft);
    setChart(chart);
    setRenderHint(QPainter::Antialiasing, true);
    setMinimumHeight(200);
    rebuildFrequencyAxis();
}

void FrequencyChart::rebuildFrequencyAxis()
{
    if (m_frequencyAxis) {
        chart()->removeAxis(m_frequencyAxis);
        delete m_frequencyAxis;
    }
    if (m_log) {
        auto* axis = new QLogValueAxis(chart());
        axis->setBase(10);
        axis->setMinorTickCount(8);
        axis->setLabelFormat(QStringLiteral("%g"));
        m_frequencyAxis = axis;
    } else {
        auto* axis = new QValueAxis(chart());
        axis->setLabelFormat(QStringLiteral("%g"));
        m_frequencyAxis = axis;
    }
    m_frequencyAxis->setTitleText(m_frequencyTitle);
    chart()->addAxis(m_frequencyAxis, Qt::AlignBottom);
    for (QAbstractSeries* s : chart()->series())
        s->attachAxis(m_frequencyAxis);
}

void FrequencyChart::setAxisTitles(const QString& frequency, const QString& value)
{
    m_frequencyTitle = frequency;
    m_frequencyAxis->setTitleText(frequency);
    m_valueAxis->setTitleText(value);
}

void FrequencyChart::setLogarithmic(bool on)
{
    if (on == m_log)
        return;
    m_log = on;
    rebuildFrequencyAxis();
}

void FrequencyChart::setCurves(const std::vector<FrequencyCurve>& curves)
{
    chart()->removeAllSeries();
    double wMin = std::numeric_limits<double>::infinity(), wMax = -wMin;
    double vMin = wMin, vMax = -wMin;
    for (const FrequencyCurve& c : curves) {
        // Lines for every curve; measured points get markers too (a second series, no legend entry).
        auto* line = new QLineSeries(chart());
        line->setName(c.name);
        QPen pen(c.color);
        pen.setWidthF(c.dashed ? 1.6 : 2.0);
        pen.setStyle(c.dashed ? Qt::DashLine : Qt::SolidLine);
        line->setPen(pen);
        line->replace(c.points);
        chart()->addSeries(line);
        line->attachAxis(m_frequencyAxis);
        line->attachAxis(m_valueAxis);
        if (c.markers) {
            auto* dots = new QScatterSeries(chart());
            dots->setName(c.name);
            dots->setColor(c.color);
            dots->setBorderColor(c.color);
            dots->setMarkerSize(7);
            dots->replace(c.points);
            chart()->addSeries(dots);
            dots->attachAxis(m_frequencyAxis);
            dots->attachAxis(m_valueAxis);
            for (QLegendMarker* marker : chart()->legend()->markers(dots))
                marker->setVisible(false);
        }
        for (const QPointF& p : c.points) {
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
                continue;
            wMin = std::min(wMin, p.x());
            wMax = std::max(wMax, p.x());
            if (!c.fitsAxis)
                continue;
            vMin = std::min(vMin, p.y());
            vMax = std::max(vMax, p.y());
        }
    }
    if (!(wMax >= wMin) || !(vMax >= vMin))
        return;
    // A little room around the values; the frequency axis exactly over the points.
    const double span = std::max(vMax - vMin, 1e-9 * std::max(1.0, std::abs(vMax)));
    auto* values = static_cast<QValueAxis*>(m_valueAxis);
    values->setRange(vMin - 0.06 * span, vMax + 0.06 * span);
    values->applyNiceNumbers();
    if (wMax <= wMin)
        wMax = wMin * (m_log ? 1.1 : 1.0) + (m_log ? 0.0 : 1.0);
    m_frequencyAxis->setRange(wMin, wMax);
}

int FrequencyChart::curveCount() const
{
    int n = 0;
    for (QAbstractSeries* s : chart()->series())
        n += s->type() == QAbstractSeries::SeriesTypeLine ? 1 : 0;
    return n;
}

QList<QPointF> FrequencyChart::curvePoints(int index) const
{
    int n = 0;
    for (QAbstractSeries* s : chart()->series())
        if (s->type() == QAbstractSeries::SeriesTypeLine && n++ == index)
            return static_cast<QLineSeries*>(s)->points();
    return {};
}

QString FrequencyChart::curveName(int index) const
{
    int n = 0;
    for (QAbstractSeries* s : chart()->series())
        if (s->type() == QAbstractSeries::SeriesTypeLine && n++ == index)
            return s->name();
    return {};
}

} // namespace hsui
