#pragma once
// What the io stage writes besides the summary (always JSON).

namespace gearilc {

enum class TraceFormat { kH5, kCsv };

struct OutputOptions {
  TraceFormat format = TraceFormat::kH5;  // trace file format
};

}  // namespace gearilc
