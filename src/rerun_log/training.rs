//! The error curve of an LMS training run.

use rerun::RecordingStream;

use super::RerunError;

/// Logs a training run's error curve (`errors[0]` before training, then one per epoch): as a
/// static bar chart `training/error_per_epoch` (visible whatever the timeline) and as scalars
/// `training_curve/error` on an `epoch` sequence.
pub fn log_training_errors(rec: &RecordingStream, errors: &[f64]) -> Result<(), RerunError> {
    rec.log_static("training/error_per_epoch", &rerun::BarChart::new(errors.to_vec()))?;
    rec.log_static("training_curve/error", &rerun::SeriesLines::new().with_names(["mean E"]))?;
    rec.send_columns(
        "training_curve/error",
        [rerun::TimeColumn::new_sequence("epoch", 0..errors.len() as i64)],
        rerun::Scalars::new(errors.iter().copied())
            .columns_of_unit_batches()
            .map_err(rerun::RecordingStreamError::from)?,
    )?;
    Ok(())
}
