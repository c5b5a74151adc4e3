//! Run-time CPU dispatch for the generated evaluations. Each method of `SystemEval` is emitted
//! as a kernel (its slice checks and straight-line body) compiled twice: for the baseline of
//! the target, and on x86-64 once more with AVX2 and FMA enabled, the copy taken when the CPU
//! running the program has them (`is_x86_feature_detected!`, cached by `std`). A user's default
//! `cargo build` then runs at the speed of `-C target-cpu=native` without building for one CPU.
//!
//! The two copies compute the same bits: Rust never contracts `a * b + c` into a fused
//! multiply-add on its own and the kernels call no `mul_add`, so the features only widen the
//! registers and shorten the instruction encoding; `sin` and `cos` are `lie_core::trig`'s, inlined
//! into both (plain `+`, `−`, `×`, so the same bits at any vector width), and the other calls go
//! to the same library functions from both.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// A method `fn name(&self, args…)` of `SystemEval` that dispatches to its kernels, and the
/// kernels themselves: public associated functions of the system's type, `name_kernel` and
/// (x86-64) `name_avx2`, so that either copy can be called, timed or compared on its own.
pub(crate) struct Dispatched {
    pub method: TokenStream,
    pub kernels: TokenStream,
}

/// Emit `name` with parameters `params` (a list like `x: &[f64], p: &[f64]`), called as
/// `args` (`x, p`), its documentation `docs`, and `body` (checks included) as the kernel.
pub(crate) fn dispatched(
    name: &str,
    params: TokenStream,
    args: TokenStream,
    docs: &[String],
    body: TokenStream,
) -> Dispatched {
    let method = format_ident!("{}", name);
    let (kernel, avx2) = kernel_names(name);
    let method_tokens = quote! {
        #(#[doc = #docs])*
        #[inline]
        fn #method(&self, #params) {
            #[cfg(target_arch = "x86_64")]
            {
                if ::std::is_x86_feature_detected!("avx2") && ::std::is_x86_feature_detected!("fma") {
                    // SAFETY: the CPU running this has the features the copy is compiled for
                    return unsafe { Self::#avx2(#args) };
                }
            }
            Self::#kernel(#args)
        }
    };
    let kernel_doc = format!(
        " `{name}` as built for the target's baseline: the slice checks and the straight-line body."
    );
    let avx2_doc = format!(" `{kernel}` compiled with AVX2 and FMA (the same bits).");
    let kernels = quote! {
        #[doc = #kernel_doc]
        #[inline(always)]
        #[allow(unused_variables, clippy::all)]
        pub fn #kernel(#params) {
            #body
        }
        #[doc = #avx2_doc]
        ///
        /// # Safety
        /// The CPU running it must have AVX2 and FMA (`is_x86_feature_detected!`).
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        #[allow(unused_variables, clippy::all)]
        pub unsafe fn #avx2(#params) {
            Self::#kernel(#args)
        }
    };
    Dispatched {
        method: method_tokens,
        kernels,
    }
}

fn kernel_names(name: &str) -> (Ident, Ident) {
    (
        format_ident!("{}_kernel", name),
        format_ident!("{}_avx2", name),
    )
}
