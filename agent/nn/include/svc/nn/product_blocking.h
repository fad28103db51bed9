// The same sums on every CPU. Eigen splits a matrix product's inner dimension into blocks
// sized from the cache sizes it reads off the running CPU (cpuid), and a float sum taken
// block by block rounds differently for another block size: the same binary, trained with the
// same seed, would learn other weights on a CPU with other caches (this machine's 48 KiB L1
// gives blocks of 304 for an inner dimension of 605, a Haswell's 32 KiB blocks of 208; a
// weight gradient's inner dimension is the batch). Every network layer calls this before its
// first product, so the blocks follow these fixed sizes instead of the CPU's.
#pragma once

namespace svc::nn {

// Idempotent and thread-safe; the sizes are those of a common x86-64 core (32 KiB L1, 1 MiB
// L2, 32 MiB L3).
void use_fixed_product_blocking();

}  // namespace svc::nn
