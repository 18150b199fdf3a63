// The cursor read-out: every output signal of hs::signalTable() at one time (the cursor's, or the
// newest sample when the mouse is off the plots), in the current display units.
#pragma once

#include "signals.hpp"

#include <QWidget>

#include <vector>

class QLabel;

namespace hsui {

class DisplayUnits;

class ReadoutPanel : public QWidget {
    Q_OBJECT
public:
    explicit ReadoutPanel(const DisplayUnits& units, QWidget* parent = nullptr);

    void show(const hs::Sample& sample, bool atCursor);
    void clear();
    // The text currently shown for a signal (tests).
    QString valueText(std::size_t signalIndex) const;

private:
    const DisplayUnits& m_units;
    QLabel* m_heading = nullptr;
    std::vector<QLabel*> m_values;
    std::vector<QLabel*> m_unitLabels;
};

} // namespace hsui
