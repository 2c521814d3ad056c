#include "protocol/net/large_buffers.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace imc::protocol::net {

void keep_large_buffers() {
#if defined(__GLIBC__)
  // Either setting alone does not help: both fix glibc's otherwise dynamic thresholds.
  (void)mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc refuses more on 64-bit
  (void)mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

}  // namespace imc::protocol::net
