//! The plumbing both faces' export macros share: one `#[no_mangle] extern "C"` function per line,
//! its body an expression the face writes (a conversion of arguments and one core call), and a
//! compile-time check of its signature against the standard's function type. Token plumbing only:
//! which functions exist, their C types and what each body calls are the face's.

/// Implementation detail of [`crate::export_fmi2!`] and [`crate::export_fmi3!`]: `prelude` items
/// (the face's `use`s) and one line per entry point, `name: TYPE = (args) -> ret => body;`. Every
/// body runs in `unsafe`: its arguments are as the face's standard describes, which the core's
/// checks take from there.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_entry_points {
    ($version:literal; prelude { $($prelude:item)* }
     $( $c_name:ident : $c_type:ident = ( $($arg:ident : $ty:ty),* ) -> $ret:ty => $body:expr ; )*) => {
        const _: () = {
            $($prelude)*
            $(
                #[doc = concat!("The ", $version, " entry point `", stringify!($c_name), "`.")]
                ///
                /// # Safety
                #[doc = concat!("Arguments must follow the ", $version, " standard for this function.")]
                #[no_mangle]
                #[allow(non_snake_case, unused_variables, clippy::too_many_arguments)]
                pub unsafe extern "C" fn $c_name($($arg: $ty),*) -> $ret {
                    // SAFETY: the arguments are as the standard describes (forwarded contract).
                    unsafe { $body }
                }
                // Compile-time check of the exact C signature against fmi-sys.
                const _: $c_type = Some($c_name);
            )*
        };
    };
}
