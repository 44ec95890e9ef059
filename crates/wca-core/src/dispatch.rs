//! Run-time CPU dispatch: the laws are compiled twice, for the x86-64 baseline and for
//! x86-64-v3 (AVX2, FMA, BMI1/2, ...), and the second runs where the CPU has it, so one
//! build runs on every x86-64 CPU at the speed of the newer ones.

use crate::allocator::{allocate_one, Allocation, Kernel};
use crate::batch::{checked_rows, BatchOutput};
use crate::error::AllocError;

/// Whether the CPU has every feature the v3 clones are compiled for; probed once.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
fn has_x86_64_v3() -> bool {
    use std::sync::atomic::{AtomicU8, Ordering};
    static PROBED: AtomicU8 = AtomicU8::new(0); // 0: not yet, 1: no, 2: yes
    match PROBED.load(Ordering::Relaxed) {
        0 => {
            use std::is_x86_feature_detected as has;
            let v3 = has!("avx")
                && has!("avx2")
                && has!("fma")
                && has!("bmi1")
                && has!("bmi2")
                && has!("lzcnt")
                && has!("movbe")
                && has!("popcnt")
                && has!("f16c");
            PROBED.store(if v3 { 2 } else { 1 }, Ordering::Relaxed);
            v3
        }
        probed => probed == 2,
    }
}

/// One command through `kernel`, compiled for the baseline: measured, a call into a v3
/// clone cost more than it saved (BENCHMARKS.md).
#[inline]
pub(crate) fn one<K: Kernel>(kernel: &K, command: [f64; 4]) -> Allocation {
    allocate_one(kernel, command)
}

/// Every row of a batch through `kernel`, after checking it.
#[allow(unsafe_code)]
pub(crate) fn rows<K: Kernel>(
    kernel: &K,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
) -> Result<(), AllocError> {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if has_x86_64_v3() {
        // SAFETY: `rows_v3` needs exactly the features `has_x86_64_v3` found on this CPU.
        return unsafe { rows_v3(kernel, commands, out) };
    }
    checked_rows(kernel, commands, out)
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[target_feature(enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,movbe,popcnt,f16c")]
fn rows_v3<K: Kernel>(
    kernel: &K,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
) -> Result<(), AllocError> {
    checked_rows(kernel, commands, out)
}

/// `Allocator` for a method whose law is its `Kernel` and whose vehicle is its `hexa` field:
/// one command and batches through this module's dispatch.
macro_rules! kernel_allocator {
    ($method:ty) => {
        impl $crate::allocator::Allocator for $method {
            fn vehicle(&self) -> &$crate::vehicle::Hexacopter {
                &self.hexa
            }
            #[inline]
            fn allocate_finite(&self, command: [f64; 4]) -> $crate::allocator::Allocation {
                $crate::dispatch::one(self, command)
            }
            fn allocate_batch(
                &self,
                commands: &[[f64; 4]],
                out: $crate::batch::BatchOutput<'_>,
            ) -> Result<(), $crate::error::AllocError> {
                $crate::dispatch::rows(self, commands, out)
            }
        }
    };
}
pub(crate) use kernel_allocator;
