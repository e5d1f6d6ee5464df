#pragma once
// Process memory figures for summary.json and the benchmarks.

namespace octometric {

/// Peak resident set size of this process so far, in MiB (VmHWM; 0 if unknown).
double peak_rss_mb();

/// Current resident set size of this process, in MiB (VmRSS; 0 if unknown).
double current_rss_mb();

/// Physical memory of the machine in MiB (0 if unknown).
double physical_memory_mb();

}  // namespace octometric
