//! Bytes in and out: a file's bytes as scenario text, the PNG of the plots, and where an export
//! goes (natively a file in the chosen folder, on the web a download: `platform`).

pub use super::platform::{now_text, save};

/// A file's bytes as scenario text: bounded, UTF-8.
pub fn text_of(bytes: &[u8]) -> Result<String, String> {
    let max = crate::sim::scenario::file::MAX_FILE_BYTES;
    if bytes.len() > max {
        return Err(format!("larger than {max} bytes (a scenario is about 2 kB)"));
    }
    String::from_utf8(bytes.to_vec()).map_err(|_| "not UTF-8 text (a TOML scenario is text)".to_string())
}

/// The whole link to share: the page's address with the fragment (web), or the fragment alone
/// (native: `dp-lab '#…'` opens it, and it can be put after the page's address).
pub fn share_url(fragment: &str) -> String {
    match super::platform::page_address() {
        Some(base) => format!("{base}#{fragment}"),
        None => format!("#{fragment}"),
    }
}

/// The PNG of `image` (cut to `crop` in pixels, if given), with the caption as its description.
pub fn png_bytes(
    image: &egui::ColorImage,
    crop: Option<egui::Rect>,
    caption: &str,
) -> Result<Vec<u8>, String> {
    let (pw, ph, data) = cropped_rgba(image, crop)?;
    super::platform::encode_png(pw, ph, &data, caption)
}

/// The RGBA bytes of `image` cut to `crop` (pixels), with their width and height.
fn cropped_rgba(image: &egui::ColorImage, crop: Option<egui::Rect>) -> Result<(u32, u32, Vec<u8>), String> {
    let [w, h] = image.size;
    let (x0, y0, x1, y1) = match crop {
        Some(r) => {
            let clamp = |v: f32, max: usize| (v.max(0.0) as usize).min(max);
            (clamp(r.min.x, w), clamp(r.min.y, h), clamp(r.max.x, w), clamp(r.max.y, h))
        }
        None => (0, 0, w, h),
    };
    if x1 <= x0 || y1 <= y0 {
        return Err("the plots are not on screen".into());
    }
    let mut data = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for y in y0..y1 {
        for px in &image.pixels[y * w + x0..y * w + x1] {
            data.extend_from_slice(&px.to_srgba_unmultiplied());
        }
    }
    let (pw, ph) = (
        u32::try_from(x1 - x0).map_err(|e| e.to_string())?,
        u32::try_from(y1 - y0).map_err(|e| e.to_string())?,
    );
    Ok((pw, ph, data))
}

/// Unix seconds as `YYYY-MM-DDTHH:MM:SSZ` (the proleptic Gregorian calendar's days from the
/// epoch, Hinnant's `civil_from_days`).
pub fn iso_of_unix(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}
