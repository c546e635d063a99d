//! Argument checks as one-line macros. Each one returns
//! `UAM_RESULT_NULL_ARGUMENT` from the enclosing exported function (through
//! the panic boundary's closure) when its pointer is NULL.
//!
//! Inputs become references (`try_ref!`, `try_mut!`); output pointers stay raw
//! (`try_out!`) and are written once, with `ptr::write`, after everything
//! else succeeded: no reference to the caller's possibly uninitialised
//! output memory is ever formed, and on error it is left untouched.

/// `*const T` → `&T`, or return `UAM_RESULT_NULL_ARGUMENT`.
macro_rules! try_ref {
    ($ptr:expr) => {
        // SAFETY: the exported function's contract: NULL or valid and aligned.
        match unsafe { ($ptr).as_ref() } {
            Some(r) => r,
            None => return $crate::result::uam_result::UAM_RESULT_NULL_ARGUMENT,
        }
    };
}

/// `*mut T` → `&mut T`, or return `UAM_RESULT_NULL_ARGUMENT`.
macro_rules! try_mut {
    ($ptr:expr) => {
        // SAFETY: the exported function's contract: NULL or valid, aligned, unaliased.
        match unsafe { ($ptr).as_mut() } {
            Some(r) => r,
            None => return $crate::result::uam_result::UAM_RESULT_NULL_ARGUMENT,
        }
    };
}

/// An output pointer: checked for NULL, kept raw until the final write.
macro_rules! try_out {
    ($ptr:expr) => {{
        let p = $ptr;
        if p.is_null() {
            return $crate::result::uam_result::UAM_RESULT_NULL_ARGUMENT;
        }
        p
    }};
}
