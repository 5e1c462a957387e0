//! The numbers of an XML attribute (`xyz="0 0.1 0"`), as every robot-description reader
//! needs them: each word a number, each finite, or a message saying which word is not.

/// The white-space separated numbers of `value`; `Err` names the first word that is not a
/// finite number (`is "1 x": "x" is not a number`). Callers check the count.
///
/// ```
/// assert_eq!(dhx_mesh::attribute_numbers(" 1 -2.5e-3\t3 "), Ok(vec![1.0, -2.5e-3, 3.0]));
/// assert!(dhx_mesh::attribute_numbers("1 inf").unwrap_err().contains("not finite"));
/// ```
pub fn attribute_numbers(value: &str) -> Result<Vec<f64>, String> {
    value
        .split_ascii_whitespace()
        .map(|word| number(value, word))
        .collect()
}

/// [`attribute_numbers`] into `out` without allocating (a URDF reads three or six numbers
/// in every origin and axis): the first `out.len()` numbers are stored, and `Ok` counts
/// every word, so a caller sees too many as well as too few.
///
/// ```
/// let mut xyz = [0.0; 3];
/// assert_eq!(dhx_mesh::attribute_numbers_into("1 2 3 4", &mut xyz), Ok(4));
/// assert_eq!(xyz, [1.0, 2.0, 3.0]);
/// assert!(dhx_mesh::attribute_numbers_into("1 2 NaN", &mut xyz).is_err());
/// ```
pub fn attribute_numbers_into(value: &str, out: &mut [f64]) -> Result<usize, String> {
    let mut count = 0;
    for word in value.split_ascii_whitespace() {
        let v = number(value, word)?;
        if let Some(slot) = out.get_mut(count) {
            *slot = v;
        }
        count += 1;
    }
    Ok(count)
}

/// One word of `value` as a finite number.
fn number(value: &str, word: &str) -> Result<f64, String> {
    let v: f64 = word
        .parse()
        .map_err(|_| format!("is {value:?}: {word:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("is {value:?}: {word:?} is not finite"))
    }
}
