// CSV of output samples: header line "t,z,y,v,p1,p2,friction,stuck,..." (signalTable() order),
// then one row per sample; numbers with std::to_chars (locale-independent, shortest round-trip).
#pragma once

#include "signals.hpp"

#include <ostream>
#include <span>
#include <string>

namespace hs {

std::string csvHeader();
std::string csvRow(const Sample& s);
void writeCsv(std::ostream& out, std::span<const Sample> samples);

} // namespace hs
