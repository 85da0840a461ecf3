//! The CSV of `dp-sim run --csv` (spec §15), made in a pipeline beside the simulation.
//!
//! The run is sequential (step k+1 needs step k), but what happens to a finished sample is not:
//! the main thread steps the simulation and hands samples over in chunks; a formatter thread
//! turns them into text ([`CsvRows`], the rows of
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

/// Samples per chunk handed to the formatter (about 170 KB of samples).
const CHUNK_SAMPLES: usize = 512;
/// Chunks in flight between two stages: the simulation runs ahead by at most this many.
const IN_FLIGHT: usize = 8;
/// Text handed to the writer at once.
const TEXT_BYTES: usize = 1 << 20;
/// The writer forces what it has written to the disk this often (streams the final sync).
const SYNC_EVERY_BYTES: usize = 4 << 20;

/// The pipeline's input end, owned by the thread that runs the simulation.
pub(super) struct CsvSink {
    chunk: Vec<Sample>,
    to_formatter: Option<SyncSender<Vec<Sample>>>,
    empty_chunks: Receiver<Vec<Sample>>,
    formatter: Option<JoinHandle<()>>,
    writer: Option<JoinHandle<io::Result<NamedTempFile>>>,
}

impl CsvSink {
    /// Starts the formatter and the writer on `file`, which receives the header first.
    pub(super) fn start(file: NamedTempFile) -> io::Result<Self> {
        let (to_formatter, chunks) = sync_channel::<Vec<Sample>>(IN_FLIGHT);
        let (chunk_back, empty_chunks) = sync_channel::<Vec<Sample>>(IN_FLIGHT + 2);
        let (to_writer, texts) = sync_channel::<String>(IN_FLIGHT);
        let (text_back, empty_texts) = sync_channel::<String>(IN_FLIGHT + 2);

        let formatter = thread::Builder::new().name("csv-format".into()).spawn(move || {
            let mut text = String::with_capacity(TEXT_BYTES + (1 << 16));
            text.push_str(&csv_header());
            text.push('\n');
            let mut rows = CsvRows::default();
            for mut chunk in chunks {
                for s in &chunk {
                    rows.write(s, &mut text);
                }
                chunk.clear();
                // The main thread may be gone (an error): the chunk is then simply dropped.
                let _ = chunk_back.try_send(chunk);
                if text.len() >= TEXT_BYTES {
                    let next =
                        empty_texts.try_recv().unwrap_or_else(|_| String::with_capacity(text.capacity()));
                    if to_writer.send(std::mem::replace(&mut text, next)).is_err() {
                        return; // the writer failed; its error is reported by `finish`
                    }
                }
            }
            if !text.is_empty() {
                let _ = to_writer.send(text);
            }
        })?;

        let writer = thread::Builder::new().name("csv-write".into()).spawn(move || {
            let mut file = file;
            let mut unsynced = 0usize;
            for mut text in texts {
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
        })?;

        Ok(Self {
            chunk: Vec::with_capacity(CHUNK_SAMPLES),
            to_formatter: Some(to_formatter),
            empty_chunks,
            formatter: Some(formatter),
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
            let tx = self.to_formatter.as_ref().ok_or(Stopped)?;
            tx.send(full).map_err(|_| Stopped)?;
        }
        Ok(())
    }

    /// Sends the last rows, waits for both stages and returns the synced file, or the first
    /// write error.
    pub(super) fn finish(mut self) -> io::Result<NamedTempFile> {
        if let Some(tx) = self.to_formatter.take() {
            if !self.chunk.is_empty() {
                let _ = tx.send(std::mem::take(&mut self.chunk));
            }
            drop(tx);
        }
        if let Some(f) = self.formatter.take() {
            f.join().map_err(|_| io::Error::other("the CSV formatter thread panicked"))?;
        }
        match self.writer.take() {
            Some(w) => w.join().map_err(|_| io::Error::other("the CSV writer thread panicked"))?,
            None => Err(io::Error::other("the CSV writer was already finished")),
        }
    }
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
        config.t_end = 0.05 * (3 * CHUNK_SAMPLES + 17) as f64;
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
            if rows == 3 * CHUNK_SAMPLES + 17 {
                break;
            }
        }
        let file = sink.finish().expect("written and synced");
        let written = std::fs::read_to_string(&path).expect("readable");
        drop(file);
        assert_eq!(written.lines().count(), rows + 1);
        assert!(written == expected, "the pipelined CSV differs from the sequential one");
    }
}
