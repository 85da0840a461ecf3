//! The window's side of the share menu (natively): exports written into a folder, an import
//! window with a path field, files dropped on the window read at once, the PNG by the `png`
//! crate. The page's side is `web.rs`, with the same names.

use super::{Share, say};
use crate::app::Lab;
use crate::app::notices::Notices;
use crate::lesson::Lesson;

/// Exports go into a folder the user chooses (the Share menu shows its field).
pub const EXPORTS_TO_A_FOLDER: bool = true;

/// The window keeps no state for sharing: no address bar, no background reads.
#[derive(Default)]
pub struct Platform {}

impl Platform {
    /// A new history entry for the next address: the window has no address bar.
    pub fn new_history_entry(&mut self) {}

    /// A frame's platform work: none natively.
    pub fn frame(&mut self, _lab: &mut Lab<'_>, _lesson_link: Option<&str>) -> Option<Lesson> {
        None
    }

    /// A file dropped on the window, read and imported at once (a lesson file is returned).
    pub fn dropped(&mut self, file: egui::DroppedFileHandle, lab: &mut Lab<'_>) -> Option<Lesson> {
        let name = file.path().display().to_string();
        match file.bytes() {
            Ok(bytes) => match super::files::text_of(&bytes) {
                Ok(text) => return Share::import(lab, &name, &text),
                Err(e) => say(lab.notices, format!("{name} was not imported: {e}"), true),
            },
            Err(e) => say(lab.notices, format!("cannot read {name}: {e}"), true),
        }
        None
    }

    /// "Import…": the import window with its path field.
    pub fn open_import(&mut self, window: &mut Option<String>, _ctx: &egui::Context, _notices: &mut Notices) {
        window.get_or_insert_with(String::new);
    }
}

/// The address a link is put after: none natively (`dp-lab '#…'` opens a fragment).
pub fn page_address() -> Option<String> {
    None
}

/// The fragment the app was opened with, read by `boot/native.rs` from the command line instead.
pub fn start_hash() -> Option<String> {
    None
}

/// Natively: the png crate's compressed PNG.
pub fn encode_png(pw: u32, ph: u32, data: &[u8], caption: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, pw, ph);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.add_itxt_chunk("Description".into(), caption.into()).map_err(|e| e.to_string())?;
    enc.add_itxt_chunk("Software".into(), "DP Lab".into()).map_err(|e| e.to_string())?;
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(data).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Writes `bytes` to `folder/name` (natively; a new name if that file exists) and says where.
pub fn save(folder: &str, name: &str, _mime: &str, bytes: &[u8]) -> Result<String, String> {
    let dir = std::path::Path::new(folder.trim());
    if !dir.is_dir() {
        return Err(format!("the export folder {} is not a folder", dir.display()));
    }
    let (stem, ext) = name.rsplit_once('.').unwrap_or((name, ""));
    let mut path = dir.join(name);
    let mut n = 2;
    while path.exists() && n < 1000 {
        path = dir.join(format!("{stem}-{n}.{ext}"));
        n += 1;
    }
    std::fs::write(&path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let shown = std::fs::canonicalize(&path).unwrap_or(path);
    Ok(shown.display().to_string())
}

/// The wall clock now as an ISO 8601 text in UTC (`2026-12-21T17:50:00Z`): when an answer was
/// given, for the answers' CSV.
pub fn now_text() -> String {
    let s = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    super::files::iso_of_unix(s)
}

/// Imports the scenario or lesson file at `path` (the import window); a lesson is returned.
pub fn import_path(lab: &mut Lab<'_>, path: &str) -> Option<Lesson> {
    let path = path.trim();
    let max = crate::sim::scenario::file::MAX_FILE_BYTES;
    let read = std::fs::metadata(path).map_err(|e| e.to_string()).and_then(|m| {
        if !m.is_file() {
            Err("not a regular file".to_string())
        } else if m.len() > max as u64 {
            Err(format!("larger than {max} bytes"))
        } else {
            std::fs::read(path).map_err(|e| e.to_string())
        }
    });
    match read {
        Ok(bytes) => match super::files::text_of(&bytes) {
            Ok(text) => return Share::import(lab, path, &text),
            Err(e) => say(lab.notices, format!("{path} was not imported: {e}"), true),
        },
        Err(e) => say(lab.notices, format!("cannot read {path}: {e}"), true),
    }
    None
}
