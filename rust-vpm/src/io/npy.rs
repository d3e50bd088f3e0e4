//! Reading NumPy `.npy` float64 arrays (C or Fortran order), naming the row and column of a
//! bad value.

use crate::error::{Result, VpmError};
use crate::io::columns::value_problem;
use std::fs;
use std::path::Path;

pub(super) fn read_npy<const N: usize>(path: &Path, names: &[&'static str; N]) -> Result<[Vec<f64>; N]> {
    let format_error = |message: String| VpmError::Format { path: path.to_path_buf(), message };
    let bytes = fs::read(path).map_err(|e| VpmError::io(path, e))?;
    // npyz multiplies the header's shape without overflow checks; a corrupt header must
    // give an error, not a panic.
    let npy = std::panic::catch_unwind(|| npyz::NpyFile::new(&bytes[..]))
        .map_err(|_| format_error("corrupt NumPy header".into()))?
        .map_err(|e| format_error(format!("not a NumPy .npy file: {e}")))?;
    let dtype = npy.dtype();
    let is_f64 =
        matches!(&dtype, npyz::DType::Plain(t) if t.type_char() == npyz::TypeChar::Float && t.size_field() == 8);
    if !is_f64 {
        return Err(format_error(format!("dtype is {}, expected float64 ('<f8')", dtype.descr())));
    }
    let shape = npy.shape();
    if shape.len() != 2 || shape[1] != N as u64 {
        let dims: Vec<String> = shape.iter().map(u64::to_string).collect();
        let found = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
        return Err(format_error(format!("shape is {found}, expected (n, {N}) with columns {}", names.join(","))));
    }
    let fortran = npy.order() == npyz::Order::Fortran;
    let rows = shape[0];
    let values: Vec<f64> = npy.into_vec().map_err(|e| format_error(format!("cannot read the data: {e}")))?;
    if rows.checked_mul(N as u64) != Some(values.len() as u64) {
        return Err(format_error(format!("shape ({rows}, {N}) does not match the {} values stored", values.len())));
    }
    let n = values.len() / N;
    let mut cols: [Vec<f64>; N] = std::array::from_fn(|_| Vec::with_capacity(n));
    for i in 0..n {
        for (j, col) in cols.iter_mut().enumerate() {
            let value = if fortran { values[j * n + i] } else { values[i * N + j] };
            if let Some(why) = value_problem(names[j], value) {
                return Err(format_error(format!("row {i}, column {j} ({}) = {value} {why}", names[j])));
            }
            col.push(value);
        }
    }
    Ok(cols)
}
