#pragma once
// What the io stage writes besides the summary (always JSON).

namespace gearilc {

enum class TraceFormat { kH5, kCsv };

// which learning trials run writes to trace.h5 (the choices' order is the key's)
enum class SaveTrials {
  kSelected,  // the baseline, the three representatives, the rejected and the terminal trial
  kTradeoff,  // the baseline and the trade-off trial
  kAll,       // every trial
};

struct OutputOptions {
  TraceFormat format = TraceFormat::kH5;        // trace file format
  SaveTrials save_trials = SaveTrials::kSelected;  // run: the trials in trace.h5
  int h5_deflate_level = 1;  // shuffle + deflate of every trace.h5 dataset; 0: uncompressed
};

}  // namespace gearilc
