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
        .map(|word| {
            let v: f64 = word
                .parse()
                .map_err(|_| format!("is {value:?}: {word:?} is not a number"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("is {value:?}: {word:?} is not finite"))
            }
        })
        .collect()
}
