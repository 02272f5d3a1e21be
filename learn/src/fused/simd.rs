//! Run-time selection of vector code without `unsafe`: [`vectorized!`] wraps a function
//! body in a `pulp` operation, which `pulp` runs inside a build of the body for the best
//! vector extension the CPU offers (AVX2 on current x86-64; the baseline elsewhere),
//! where the compiler turns its loops into vector code.
//!
//! The body goes into the operation's `with_simd` itself (marked `#[inline(always)]`),
//! not behind a closure: a closure's body may be compiled outside the vector build.

/// `fn name<'a>(args) -> T { body }` (or without `-> T`) whose body runs under `pulp`'s dispatch. Argument
/// types name their lifetime `'a` explicitly.
macro_rules! vectorized {
    ($(#[$doc:meta])* fn $name:ident<$lt:lifetime>($($arg:ident: $ty:ty),*) $body:block) => {
        vectorized! { $(#[$doc])* fn $name<$lt>($($arg: $ty),*) -> () $body }
    };
    ($(#[$doc:meta])* fn $name:ident<$lt:lifetime>($($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {
        $(#[$doc])*
        #[allow(clippy::unused_unit)]
        pub fn $name<$lt>($($arg: $ty),*) -> $ret {
            struct Op<$lt> {
                $($arg: $ty,)*
                _life: std::marker::PhantomData<&$lt ()>,
            }
            impl<$lt> pulp::WithSimd for Op<$lt> {
                type Output = $ret;
                #[inline(always)]
                fn with_simd<S: pulp::Simd>(self, _simd: S) -> $ret {
                    let Op { $($arg,)* .. } = self;
                    $body
                }
            }
            pulp::Arch::new().dispatch(Op { $($arg,)* _life: std::marker::PhantomData })
        }
    };
}

pub(crate) use vectorized;
