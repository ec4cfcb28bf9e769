//! Reading a finished results file back and describing it (issue 12):
//! `cranesim summarize` (per metric: count, mean, sd, quantiles; per status:
//! count) and `cranesim compare` (two files of the same model side by side,
//! the differences of the means with 95 % confidence intervals).
//!
//! One concept per file: [`results_file`] reads the table and its metadata,
//! [`stats`] holds the descriptive statistics, [`student_t`] the Student-t
//! quantile the intervals need, [`summary`] and [`compare`] build what the
//! commands print (as data, so the CLI renders text or JSON from the same
//! values); [`rank`] the Spearman sensitivity ranking and [`groups`] the
//! `--by` split of `cranesim report`, [`timeseries_file`] the time series
//! it plots; [`arrow_types`] reads the Arrow types other tools write as
//! the ones cranesim writes.

pub mod arrow_types;
pub mod compare;
pub mod groups;
pub mod rank;
pub mod results_file;
pub mod stats;
pub mod student_t;
pub mod summary;
pub mod timeseries_file;
