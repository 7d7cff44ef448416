//! The files a request uploads: the body itself (one file, what the endpoint takes), or the
//! named parts of a `multipart/form-data` body (RFC 7578), as a browser's `FormData` sends
//! them — several files in one request, and a lifting body's table of any length (a URL holds
//! 8 KiB).

/// The names a part may have, and what each is.
pub(super) const PARTS: [(&str, &str); 5] = [
    (
        "wind_profile",
        "a measured wind profile (CSV, Wyoming, SPC, IGRA 2)",
    ),
    (
        "profiles",
        "a site's set of profiles (a long table in CSV or Parquet, or an IGRA 2 file)",
    ),
    (
        "stations",
        "NOAA's IGRA 2 station list, the elevations of a set's stations",
    ),
    ("targets", "a batch's target list (CSV)"),
    ("body_table", "a lifting body's coefficient table (CSV)"),
];

/// The parts of `body` sent with content type `content_type` (multipart/form-data): each
/// part's name and bytes, names checked to be among [`PARTS`] and given once.
///
/// # Errors
/// A message for a body that is not well-formed multipart, or a part of no known name.
pub(super) fn parts<'a>(
    content_type: &str,
    body: &'a [u8],
) -> Result<Vec<(String, &'a [u8])>, String> {
    let boundary = content_type
        .split(';')
        .skip(1)
        .filter_map(|p| p.trim().strip_prefix("boundary="))
        .next()
        .map(|b| b.trim_matches('"'))
        .filter(|b| !b.is_empty() && b.len() <= 70)
        .ok_or("a multipart/form-data body without its boundary")?;
    let delimiter = format!("--{boundary}");
    let delimiter = delimiter.as_bytes();
    // the first delimiter (a preamble before it is ignored)
    let mut rest = match find(body, delimiter) {
        Some(k) => &body[k + delimiter.len()..],
        None => return Err("a multipart body without its first boundary".into()),
    };
    let mut out: Vec<(String, &[u8])> = Vec::new();
    loop {
        if rest.starts_with(b"--") {
            return Ok(out); // the closing delimiter
        }
        rest = rest
            .strip_prefix(b"\r\n")
            .ok_or("a multipart boundary not followed by a line end")?;
        let head_end =
            find(rest, b"\r\n\r\n").ok_or("a multipart part without its headers' end")?;
        let head =
            std::str::from_utf8(&rest[..head_end]).map_err(|_| "a part's headers are not UTF-8")?;
        let data = &rest[head_end + 4..];
        let mut close = Vec::with_capacity(delimiter.len() + 2);
        close.extend_from_slice(b"\r\n");
        close.extend_from_slice(delimiter);
        let end = find(data, &close).ok_or("a multipart part without its closing boundary")?;
        let name = part_name(head).ok_or(
            "a multipart part without a name (Content-Disposition: form-data; name=\"…\")",
        )?;
        if !PARTS.iter().any(|(n, _)| *n == name) {
            return Err(format!(
                "a part named {name:?}: the parts are {}",
                PARTS
                    .iter()
                    .map(|(n, what)| format!("{n} ({what})"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        if out.iter().any(|(n, _)| *n == name) {
            return Err(format!("the part {name} is given twice"));
        }
        out.push((name, &data[..end]));
        rest = &data[end + close.len()..];
    }
}

/// The `name` of a part's `Content-Disposition: form-data; name="…"` header.
fn part_name(head: &str) -> Option<String> {
    let disposition = head.split("\r\n").find_map(|line| {
        let (k, v) = line.split_once(':')?;
        k.trim()
            .eq_ignore_ascii_case("content-disposition")
            .then_some(v)
    })?;
    disposition.split(';').find_map(|p| {
        let v = p.trim().strip_prefix("name=")?;
        Some(v.trim_matches('"').to_owned())
    })
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_browser_s_form_data_gives_its_named_parts() {
        let body = b"preamble\r\n--XyZ\r\nContent-Disposition: form-data; name=\"body_table\"; filename=\"kite.csv\"\r\nContent-Type: text/csv\r\n\r\nalpha_deg,lift\r\n0,1\r\n--XyZ\r\ncontent-disposition: form-data; name=\"wind_profile\"\r\n\r\nheight_m,speed_m_per_s\r\n--XyZ--\r\n";
        let p = parts("multipart/form-data; boundary=XyZ", body).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].0, "body_table");
        assert_eq!(p[0].1, b"alpha_deg,lift\r\n0,1");
        assert_eq!(
            p[1],
            ("wind_profile".to_owned(), &b"height_m,speed_m_per_s"[..])
        );
        // quoted boundary
        let q = parts("multipart/form-data; boundary=\"XyZ\"", body).unwrap();
        assert_eq!(q, p);
    }

    #[test]
    fn malformed_bodies_unknown_and_repeated_parts_are_refused() {
        let part = |name: &str| {
            format!("--B\r\nContent-Disposition: form-data; name=\"{name}\"\r\n\r\nx\r\n")
        };
        let ct = "multipart/form-data; boundary=B";
        for (body, says) in [
            (
                format!("{}--B--", part("config")),
                "a part named \"config\"",
            ),
            (
                format!("{}{}--B--", part("targets"), part("targets")),
                "given twice",
            ),
            (
                "--B\r\nContent-Disposition: form-data\r\n\r\nx\r\n--B--".into(),
                "without a name",
            ),
            (
                "--B\r\nContent-Disposition: form-data; name=\"targets\"\r\n\r\nx".into(),
                "closing boundary",
            ),
            ("no boundary here".into(), "first boundary"),
        ] {
            let e = parts(ct, body.as_bytes()).unwrap_err();
            assert!(e.contains(says), "{e}");
        }
        assert!(parts("multipart/form-data", b"")
            .unwrap_err()
            .contains("boundary"));
    }
}
