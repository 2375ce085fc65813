// How much of the machine this process may use: for every pool of worker threads, whether
// it renders, encodes or compares images.
#pragma once

namespace kinema {

// The number of CPUs this process may run on: its CPU affinity (sched_getaffinity), which
// Slurm, taskset and cgroup cpusets set, rather than the machine's core count. At least 1.
int usable_cpu_count();

}  // namespace kinema
