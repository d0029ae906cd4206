//! GenCase's mk lists (`10-15,20`): comma-separated values and inclusive ranges, as case files
//! write them and as the processed case and the run log list mks.

/// Expands an mk list: comma-separated values and inclusive ranges (`10-15,20`).
pub fn parse_mk_list(raw: &str) -> Result<Vec<u32>, String> {
    let mut out = Vec::new();
    for part in raw.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let parse = |s: &str| {
            s.trim()
                .parse::<u32>()
                .map_err(|_| format!("'{s}' is not an mk number in the list '{raw}'"))
        };
        if let Some((a, b)) = part.split_once('-') {
            let (a, b) = (parse(a)?, parse(b)?);
            if b < a {
                return Err(format!("the range '{part}' is reversed"));
            }
            if b - a > 65535 {
                return Err(format!("the range '{part}' is too large"));
            }
            out.extend(a..=b);
        } else {
            out.push(parse(part)?);
        }
    }
    if out.is_empty() {
        return Err(format!("empty mk list '{raw}'"));
    }
    Ok(out)
}

/// Writes mks in GenCase's list form, the inverse of [`parse_mk_list`]: sorted, without repeats,
/// runs of consecutive values joined by `-` (`10-11,20`).
pub fn format_mk_list(values: &[u32]) -> String {
    let mut v = values.to_vec();
    v.sort_unstable();
    v.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}-{}", v[i], v[j])
        } else {
            v[i].to_string()
        });
        i = j + 1;
    }
    parts.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mk_lists_format_as_gencase_writes_them() {
        assert_eq!(format_mk_list(&[10, 11, 20]), "10-11,20");
        assert_eq!(format_mk_list(&[1]), "1");
        assert_eq!(
            format_mk_list(&[43, 19, 20, 21, 40, 42, 20]),
            "19-21,40,42-43"
        );
        assert_eq!(format_mk_list(&[]), "");
        assert_eq!(
            parse_mk_list(&format_mk_list(&[3, 5, 6, 7])).unwrap(),
            [3, 5, 6, 7]
        );
    }

    #[test]
    fn mk_list_ranges() {
        assert_eq!(parse_mk_list("10-12,20").unwrap(), vec![10, 11, 12, 20]);
        assert!(parse_mk_list("12-10").unwrap_err().contains("reversed"));
        assert!(parse_mk_list("a").unwrap_err().contains("'a'"));
    }
}
