//! The CSV of `dp-sim run --csv` (spec §15), made in a pipeline beside the simulation.
//!
//! The run is sequential (step k+1 needs step k), but what happens to a finished sample is not:
//! the main thread steps the simulation and hands samples over in chunks; two formatter threads,
//! in turn, make them into text ([`CsvRows`], the rows of
//! [`write_csv_row`](crate::sim::signals::write_csv_row): shortest round-trip reals); a writer
//! thread writes the text and forces it to the disk every [`SYNC_EVERY_BYTES`], so that the final `fdatasync`
//! before the rename (nothing half-written replaces a good file) has little left to wait for.
//! On two cores the three stages overlap: the whole process costs about the longest stage, not
//! their sum (docs/PERFORMANCE.md). The bytes are exactly those of the sequential
//! writer: chunks keep their order and every row is formatted by the same function.
//!
//! Buffers go back to the stage that fills them, so the pipeline allocates only while it fills.

use std::io::{self, Write};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::{self, JoinHandle};

use tempfile::NamedTempFile;

use crate::sim::Sample;
use crate::sim::signals::{CsvRows, csv_header};

/// Samples per chunk handed to a formatter (about 170 KB of samples).
const CHUNK_SAMPLES: usize = 512;
/// Chunks in flight between two stages: the simulation runs ahead by at most this many.
const IN_FLIGHT: usize = 8;
/// Formatter threads: chunk k goes to formatter k mod [`FORMATTERS`], and the writer takes their
/// texts in the same turn, so the file has the rows in order. Formatting is the pipeline's
/// longest stage (a row of 40 shortest round-trip reals costs more than the step that made it):
/// two share it, so on two cores it runs beside the simulation instead of after it.
const FORMATTERS: usize = 2;
/// The writer forces what it has written to the disk this often (streams the final sync).
const SYNC_EVERY_BYTES: usize = 4 << 20;

/// The pipeline's input end, owned by the thread that runs the simulation.
pub(super) struct CsvSink {
    chunk: Vec<Sample>,
    /// Chunks sent so far: the next goes to formatter `sent % FORMATTERS`.
    sent: usize,
    to_formatters: Vec<SyncSender<Vec<Sample>>>,
    empty_chunks: Receiver<Vec<Sample>>,
    formatters: Vec<JoinHandle<()>>,
    writer: Option<JoinHandle<io::Result<NamedTempFile>>>,
}

/// One formatter's text channel as the writer holds it: full texts in, empty ones back.
type TextChannel = (Receiver<String>, SyncSender<String>);

impl CsvSink {
    /// Starts the formatters and the writer on `file`, which receives the header first.
    pub(super) fn start(file: NamedTempFile) -> io::Result<Self> {
        let (chunk_back, empty_chunks) = sync_channel::<Vec<Sample>>(FORMATTERS * IN_FLIGHT + 2);
        let (mut to_formatters, mut formatters, mut texts) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..FORMATTERS {
            let (to_formatter, chunks) = sync_channel::<Vec<Sample>>(IN_FLIGHT);
            let (to_writer, full_texts) = sync_channel::<String>(IN_FLIGHT);
            let (text_back, empty_texts) = sync_channel::<String>(IN_FLIGHT + 2);
            let chunk_back = chunk_back.clone();
            let formatter = thread::Builder::new().name(format!("csv-format-{k}")).spawn(move || {
                let mut rows = CsvRows::default();
                for mut chunk in chunks {
                    let mut text = empty_texts.try_recv().unwrap_or_default();
                    for s in &chunk {
                        rows.write(s, &mut text);
                    }
                    chunk.clear();
                    // The main thread may be gone (an error): the chunk is then simply dropped.
                    let _ = chunk_back.try_send(chunk);
                    if to_writer.send(text).is_err() {
                        return; // the writer failed; its error is reported by `finish`
                    }
                }
            })?;
            to_formatters.push(to_formatter);
            formatters.push(formatter);
            texts.push((full_texts, text_back));
        }
        let writer =
            thread::Builder::new().name("csv-write".into()).spawn(move || write_texts(file, &texts))?;
        Ok(Self {
            chunk: Vec::with_capacity(CHUNK_SAMPLES),
            sent: 0,
            to_formatters,
            empty_chunks,
            formatters,
            writer: Some(writer),
        })
    }

    /// Queues one CSV row. `Err` means the writer has stopped (a write error): stop the run and
    /// call [`finish`](Self::finish) for the error.
    pub(super) fn push(&mut self, s: &Sample) -> Result<(), Stopped> {
        self.chunk.push(*s);
        if self.chunk.len() == CHUNK_SAMPLES {
            let next = self.empty_chunks.try_recv().unwrap_or_else(|_| Vec::with_capacity(CHUNK_SAMPLES));
            let full = std::mem::replace(&mut self.chunk, next);
            self.send(full)?;
        }
        Ok(())
    }

    /// Hands a chunk to the formatter whose turn it is.
    fn send(&mut self, chunk: Vec<Sample>) -> Result<(), Stopped> {
        let tx = self.to_formatters.get(self.sent % FORMATTERS).ok_or(Stopped)?;
        tx.send(chunk).map_err(|_| Stopped)?;
        self.sent += 1;
        Ok(())
    }

    /// Sends the last rows, waits for every stage and returns the synced file, or the first
    /// write error.
    pub(super) fn finish(mut self) -> io::Result<NamedTempFile> {
        if !self.chunk.is_empty() {
            let last = std::mem::take(&mut self.chunk);
            let _ = self.send(last);
        }
        self.to_formatters.clear();
        for f in self.formatters.drain(..) {
            f.join().map_err(|_| io::Error::other("a CSV formatter thread panicked"))?;
        }
        match self.writer.take() {
            Some(w) => w.join().map_err(|_| io::Error::other("the CSV writer thread panicked"))?,
            None => Err(io::Error::other("the CSV writer was already finished")),
        }
    }
}

/// The writer: the header, then the formatters' texts in turn (chunk k from formatter
/// k mod [`FORMATTERS`]) until the one whose turn it is has no more, synced as it goes.
fn write_texts(mut file: NamedTempFile, texts: &[TextChannel]) -> io::Result<NamedTempFile> {
    let mut header = csv_header();
    header.push('\n');
    file.write_all(header.as_bytes())?;
    let mut unsynced = 0usize;
    for (full_texts, text_back) in texts.iter().cycle() {
        // A closed channel in its turn: the chunk numbered next was never made.
        let Ok(mut text) = full_texts.recv() else { break };
        file.write_all(text.as_bytes())?;
        unsynced += text.len();
        text.clear();
        let _ = text_back.try_send(text);
        if unsynced >= SYNC_EVERY_BYTES {
            file.as_file().sync_data()?;
            unsynced = 0;
        }
    }
    file.flush()?;
    file.as_file().sync_data()?;
    Ok(file)
}

/// The writer stopped early; [`CsvSink::finish`] says why.
#[derive(Debug)]
pub(super) struct Stopped;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::signals::write_csv_row;
    use crate::sim::{ScenarioConfig, Simulation};

    /// The pipeline writes exactly the bytes of the sequential formatter, chunk boundaries and
    /// the last partial chunk included.
    #[test]
    fn the_pipeline_writes_the_sequential_bytes() {
        let mut config = ScenarioConfig::paper1();
        config.t_end = 0.05 * (5 * CHUNK_SAMPLES + 17) as f64;
        let mut sim = Simulation::with_history(config, 1).expect("paper1 is valid");
        let mut expected = csv_header();
        expected.push('\n');
        let tmp = NamedTempFile::new().expect("a temporary file");
        let path = tmp.path().to_path_buf();
        let mut sink = CsvSink::start(tmp).expect("threads start");
        let mut rows = 0;
        while let Ok(s) = sim.step() {
            write_csv_row(&s, &mut expected);
            sink.push(&s).expect("the writer runs");
            rows += 1;
            if rows == 5 * CHUNK_SAMPLES + 17 {
                break;
            }
        }
        let file = sink.finish().expect("written and synced");
        let written = std::fs::read_to_string(&path).expect("readable");
        drop(file);
        assert_eq!(written.lines().count(), rows + 1);
        assert!(written == expected, "the pipelined CSV differs from the sequential one");
    }

    /// Without a row the file is the header alone (the writer writes it, not a formatter).
    #[test]
    fn a_run_without_rows_writes_the_header() {
        let tmp = NamedTempFile::new().expect("a temporary file");
        let path = tmp.path().to_path_buf();
        let file = CsvSink::start(tmp).expect("threads start").finish().expect("written and synced");
        let written = std::fs::read_to_string(&path).expect("readable");
        drop(file);
        assert_eq!(written, format!("{}\n", csv_header()));
    }
}
