// The fit report (the fit dialog's Export report...): what the fit found and how far to trust it,
// as one self-contained HTML file (the plots inline as PNG data) or a PDF (QPdfWriter through
// QTextDocument, A4, paginated): the measurement, the fitted values with their standard errors
// (plain and corrected for correlated residuals) and profile-likelihood intervals in the units
// chosen, the search, the signals' RMS and R^2, the misfit diagnostics, the warnings with their
// figures, the correlations and the plots (each signal's overlay and residuals).
#pragma once

#include "fit.hpp"
#include "fit_units.hpp"

#include <QImage>
#include <QString>

#include <functional>
#include <vector>

namespace hsui {

struct FitReportImage {
    QString caption;
    QImage image;
};

struct FitReport {
    QString title;
    QString measurement; // its source and span, as the dialog says it
    const hs::FitResult* result = nullptr;
    hs::FitUnits units;
    std::vector<FitReportImage> images;
};

// The report's HTML; imageSource(i) is the src of image i (a data URL, or a resource name), shown
// imageWidth pixels wide (0: its own width).
QString fitReportHtml(const FitReport& report, const std::function<QString(std::size_t)>& imageSource,
                      int imageWidth = 0);

// Write the report to path: PDF when it ends in .pdf, else HTML; atomically (QSaveFile). Empty on
// success, else the message naming the file and why.
QString writeFitReport(const QString& path, const FitReport& report);

} // namespace hsui
