//! A campaign's summary: percentiles of every figure, the failed and faulted runs, the worst
//! runs, and the provenance (file hashes, seeds, resolved parameters, git commit).
//!
//! Percentiles interpolate linearly between the two nearest order statistics (p of n
//! values sorted: position p/100·(n − 1)), over the runs that report the figure.

use super::Campaign;
use super::table::Table;
use serde_json::{Value as Json, json};

/// Percentiles reported.
pub const PERCENTILES: [f64; 7] = [1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0];

/// The `p`-th percentile of sorted `xs` (see the module); `None` when empty.
pub fn percentile(xs: &[f64], p: f64) -> Option<f64> {
    let last = xs.len().checked_sub(1)?;
    #[allow(clippy::cast_precision_loss)]
    let pos = p / 100.0 * last as f64;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let lo = (pos.floor() as usize).min(last);
    let hi = (lo + 1).min(last);
    #[allow(clippy::cast_precision_loss)]
    let frac = pos - lo as f64;
    let a = *xs.get(lo)?;
    let b = *xs.get(hi)?;
    Some(a + (b - a) * frac)
}

/// Statistics of one figure over the runs.
pub fn figure_stats(table: &Table, key: &str) -> Json {
    let mut values: Vec<(f64, u64)> = table
        .rows
        .iter()
        .filter_map(|r| r.figure(key).map(|v| (v, r.run)))
        .filter(|(v, _)| v.is_finite())
        .collect();
    values.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let xs: Vec<f64> = values.iter().map(|v| v.0).collect();
    let mut stats = serde_json::Map::new();
    stats.insert("count".to_owned(), json!(xs.len()));
    if let (Some(min), Some(max)) = (values.first(), values.last()) {
        #[allow(clippy::cast_precision_loss)]
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        stats.insert("mean".to_owned(), json!(mean));
        stats.insert("min".to_owned(), json!(min.0));
        stats.insert("min_run".to_owned(), json!(min.1));
        for p in PERCENTILES {
            stats.insert(format!("p{p}"), json!(percentile(&xs, p)));
        }
        stats.insert("max".to_owned(), json!(max.0));
        stats.insert("max_run".to_owned(), json!(max.1));
    }
    Json::Object(stats)
}

/// The worst runs by the campaign's ranking figure: (run, value), worst first.
pub fn worst(campaign: &Campaign, table: &Table) -> (Option<String>, Vec<(u64, f64)>) {
    let Some(figure) = campaign
        .worst
        .figure
        .clone()
        .or_else(|| campaign.figures.first().cloned())
        .or_else(|| table.figure_keys().first().cloned())
    else {
        return (None, Vec::new());
    };
    let mut ranked: Vec<(u64, f64)> = table
        .rows
        .iter()
        .filter_map(|r| r.figure(&figure).map(|v| (r.run, v)))
        .collect();
    ranked.sort_by(|a, b| {
        let order = a.1.total_cmp(&b.1);
        let order = if campaign.worst.lowest {
            order
        } else {
            order.reverse()
        };
        order.then(a.0.cmp(&b.0))
    });
    ranked.truncate(campaign.worst.count);
    (Some(figure), ranked)
}

/// The provenance: what produced the table.
pub fn provenance(campaign: &Campaign) -> Json {
    let s = &campaign.sources;
    let resolved = s.documents(&campaign.set, &[]).ok();
    let vary: Vec<Json> = campaign
        .vary
        .iter()
        .map(|v| json!({ "key": v.key, "distribution": format!("{:?}", v.dist), "scale": v.scale }))
        .collect();
    json!({
        "campaign_file": campaign.path.display().to_string(),
        "campaign_sha256": super::sha256(&campaign.text),
        "campaign_hash": campaign.hash(),
        "scenario_file": s.scenario_path.display().to_string(),
        "scenario_sha256": super::sha256(&s.scenario_text),
        "vehicle_file": s.vehicle_path.display().to_string(),
        "vehicle_sha256": super::sha256(&s.vehicle_text),
        "campaign_seed": campaign.seed,
        "run_seeds": "each run's inputs: ChaCha20 seeded with SHA-256(\"host-sim campaign\", campaign seed, run, key); seed inputs are columns of the table",
        "set": campaign.set.iter().map(|o| (o.key.text.clone(), o.value.clone())).collect::<std::collections::BTreeMap<_, _>>(),
        "vary": vary,
        "resolved_scenario": resolved.as_ref().map(|r| &r.0),
        "resolved_vehicle": resolved.as_ref().map(|r| &r.1),
        "git_commit": super::git_commit(),
        "host_sim_version": env!("CARGO_PKG_VERSION"),
    })
}

/// The summary of a whole table (`shard`: which part it is, if not all).
pub fn summarize(campaign: &Campaign, table: &Table, shard: Option<(u64, u64)>) -> Json {
    let failed: Vec<u64> = table
        .rows
        .iter()
        .filter(|r| r.failed())
        .map(|r| r.run)
        .collect();
    let faulted: Vec<u64> = table
        .rows
        .iter()
        .filter(|r| r.faulted())
        .map(|r| r.run)
        .collect();
    let figures: serde_json::Map<String, Json> = table
        .figure_keys()
        .into_iter()
        .map(|k| {
            let stats = figure_stats(table, &k);
            (k, stats)
        })
        .collect();
    let (figure, ranked) = worst(campaign, table);
    let worst: Vec<Json> = ranked
        .iter()
        .map(|(run, v)| {
            let inputs: serde_json::Map<String, Json> = campaign
                .inputs(*run)
                .into_iter()
                .map(|(k, v)| (k, serde_json::to_value(v).unwrap_or(Json::Null)))
                .collect();
            json!({ "run": run, "value": v, "inputs": inputs,
                    "replay": format!("host-sim run --campaign {} --index {run}", campaign.path.display()) })
        })
        .collect();
    let errors: Vec<Json> = table
        .rows
        .iter()
        .filter(|r| r.failed())
        .map(|r| json!({ "run": r.run, "error": r.error }))
        .collect();
    json!({
        "name": campaign.name,
        "runs": campaign.runs,
        "shard": shard.map(|(i, n)| json!({ "index": i, "count": n })),
        "rows": table.rows.len(),
        "ok": table.rows.len() - failed.len(),
        "failed": { "count": failed.len(), "runs": failed, "errors": errors },
        "faulted": { "count": faulted.len(), "runs": faulted },
        "figures": figures,
        "worst": { "figure": figure, "lowest_is_worst": campaign.worst.lowest, "runs": worst },
        "provenance": provenance(campaign),
    })
}

/// The summary as text.
pub fn text(summary: &Json) -> String {
    let mut s = format!(
        "{}\n  {} runs: {} ok, {} failed {}, {} with faults latched {}\n",
        summary["name"].as_str().unwrap_or_default(),
        summary["rows"],
        summary["ok"],
        summary["failed"]["count"],
        summary["failed"]["runs"],
        summary["faulted"]["count"],
        summary["faulted"]["runs"],
    );
    s.push_str(&format!(
        "  {:<28} {:>11} {:>11} {:>11} {:>11} {:>11}\n",
        "figure", "min", "p5", "p50", "p95", "max"
    ));
    if let Some(figures) = summary["figures"].as_object() {
        for (k, st) in figures {
            let f = |name: &str| {
                st[name]
                    .as_f64()
                    .map_or_else(|| "n/a".to_owned(), |v| format!("{v:.4}"))
            };
            s.push_str(&format!(
                "  {k:<28} {:>11} {:>11} {:>11} {:>11} {:>11}\n",
                f("min"),
                f("p5"),
                f("p50"),
                f("p95"),
                f("max")
            ));
        }
    }
    if let Some(runs) = summary["worst"]["runs"].as_array() {
        s.push_str(&format!(
            "  worst by {}: ",
            summary["worst"]["figure"].as_str().unwrap_or("?")
        ));
        let named: Vec<String> = runs
            .iter()
            .map(|r| {
                format!(
                    "run {} ({:.4})",
                    r["run"],
                    r["value"].as_f64().unwrap_or(f64::NAN)
                )
            })
            .collect();
        s.push_str(&named.join(", "));
        s.push('\n');
        if let Some(replay) = runs.first().and_then(|r| r["replay"].as_str()) {
            s.push_str(&format!("  replay the worst: {replay}\n"));
        }
    }
    s.push_str(&format!(
        "  commit {}, campaign {}\n",
        summary["provenance"]["git_commit"].as_str().unwrap_or("?"),
        summary["provenance"]["campaign_hash"]
            .as_str()
            .unwrap_or("?")
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let xs = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&xs, 0.0), Some(1.0));
        assert_eq!(percentile(&xs, 50.0), Some(3.0));
        assert_eq!(percentile(&xs, 100.0), Some(5.0));
        assert_eq!(percentile(&xs, 25.0), Some(2.0));
        assert_eq!(percentile(&xs, 90.0), Some(4.6));
        assert_eq!(percentile(&[7.0], 95.0), Some(7.0));
        assert_eq!(percentile(&[], 50.0), None);
    }
}
