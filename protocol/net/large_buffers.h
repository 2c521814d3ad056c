// Process-wide allocator setting for programs that move multi-MB messages again and
// again (the master's snapshots, a replica's restores). glibc serves blocks above its
// mmap threshold with fresh mmap()s and returns freed heap tops to the OS, so every
// snapshot's buffers (canonical bytes, blob, frame, the replica's copies: ~100 MB at
// 312k faces) were faulted in page by page each time; on the development VM that was
// most of a resync (BM_Resync/320000 p50 390 -> 120 ms). keep_large_buffers() raises
// the mmap threshold to glibc's maximum (32 MiB on 64-bit) and the trim threshold to
// 1 GiB, so freed buffers are reused. Costs: the process keeps its peak heap mapped.
// Idempotent; a no-op off glibc. Not on the replicated path (results never depend
// on where memory comes from).
#pragma once

namespace imc::protocol::net {

void keep_large_buffers();

}  // namespace imc::protocol::net
