//! The command line of `end_to_end` (see the crate docs of `main.rs`).

pub struct Options {
    /// Measured runs per row.
    pub runs: usize,
    /// Discarded rounds before them.
    pub warmup: usize,
    /// Simulated seconds of case 1.
    pub stop_time: f64,
    /// Only the rows whose key starts with one of these.
    pub only: Option<Vec<String>>,
    /// Print the table as Markdown.
    pub markdown: bool,
}

impl Options {
    /// The options of this process's arguments; `--smoke` (CI) overrides runs, warm-up and
    /// stop time, so that every row runs once, briefly.
    pub fn from_args() -> Result<Options, String> {
        let mut options = Options {
            runs: 5,
            warmup: 1,
            stop_time: 10.0,
            only: None,
            markdown: false,
        };
        let mut smoke = false;
        let mut args = std::env::args().skip(1);
        while let Some(arg) = args.next() {
            let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value"));
            match arg.as_str() {
                "--runs" => options.runs = value()?.parse().map_err(|e| format!("--runs: {e}"))?,
                "--warmup" => {
                    options.warmup = value()?.parse().map_err(|e| format!("--warmup: {e}"))?
                }
                "--stop-time" => {
                    options.stop_time = value()?.parse().map_err(|e| format!("--stop-time: {e}"))?
                }
                "--only" => options.only = Some(value()?.split(',').map(str::to_owned).collect()),
                "--smoke" => smoke = true,
                "--markdown" => options.markdown = true,
                other => return Err(format!("unknown argument `{other}` (see the doc comment)")),
            }
        }
        if smoke {
            options.runs = 1;
            options.warmup = 0;
            options.stop_time = 0.05;
        }
        if options.runs == 0 {
            return Err("--runs must be at least 1".to_owned());
        }
        Ok(options)
    }

    /// The row with key `key` is wanted (no `--only`, or a prefix of it given).
    pub fn wanted(&self, key: &str) -> bool {
        self.only
            .as_ref()
            .is_none_or(|keys| keys.iter().any(|k| key.starts_with(k.as_str())))
    }
}
