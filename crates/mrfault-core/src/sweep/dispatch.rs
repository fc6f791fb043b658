//! The builds of the sweep kernel's passes: one generic function compiled for the
//! baseline target, AVX2 and AVX-512F, chosen at run time.

/// Which build of the fused pass runs; every level gives the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dispatch {
    /// The crate's target (SSE2 on x86-64): two lanes per instruction.
    Baseline,
    /// AVX2: four lanes per instruction.
    Avx2,
    /// AVX-512F: eight lanes per instruction.
    Avx512,
}

impl Dispatch {
    /// The levels this processor can run, baseline first.
    pub fn available() -> Vec<Dispatch> {
        let mut out = vec![Dispatch::Baseline];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                out.push(Dispatch::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                out.push(Dispatch::Avx512);
            }
        }
        out
    }

    /// The widest level available.
    pub fn best() -> Dispatch {
        *Self::available()
            .last()
            .expect("the baseline is always there")
    }

    /// Its name: `"baseline"`, `"avx2"` or `"avx512"`.
    pub fn name(self) -> &'static str {
        match self {
            Dispatch::Baseline => "baseline",
            Dispatch::Avx2 => "avx2",
            Dispatch::Avx512 => "avx512",
        }
    }
}
