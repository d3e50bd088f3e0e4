//! C ABI of rust-vpm (placeholder while the API is written).
#[no_mangle]
pub extern "C" fn vpm_abi_version() -> i32 {
    1
}
