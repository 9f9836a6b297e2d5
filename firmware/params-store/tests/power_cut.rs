//! A power cut at every operation of a save leaves the old table or the new one, whole.
#![allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)] // small test sizes and values

mod support;

use auv_params_store::{ParamStore, Table};
use support::{CutFlash, PAGE, Tear};

/// Pages of the test range (what the autopilot reserves: 4 × 2 KiB).
const PAGES: usize = 4;
/// Entries per table: the autopilot's parameter count.
const ENTRIES: u16 = 31;

fn table(generation: u32) -> Vec<(u16, f32)> {
    (0..ENTRIES)
        .map(|i| (101 + i, generation as f32 * 100.0 + f32::from(i)))
        .collect()
}

fn open(flash: CutFlash) -> ParamStore<CutFlash> {
    ParamStore::open(flash, 0..(PAGES * PAGE) as u32).unwrap()
}

fn load(flash: &CutFlash) -> Table {
    open(flash.reboot()).load_blocking().unwrap()
}

/// The flash after `saves` complete saves of tables 1..=saves.
fn after_saves(saves: u32) -> CutFlash {
    let mut store = open(CutFlash::new(PAGES));
    store.load_blocking().unwrap();
    for generation in 1..=saves {
        assert_eq!(store.save_blocking(&table(generation)), Ok(generation));
    }
    store.into_flash().reboot()
}

/// Operations of one complete save from `flash`.
fn save_ops(flash: &CutFlash, generation: u32) -> u64 {
    let mut store = open(flash.reboot());
    store.load_blocking().unwrap();
    assert_eq!(store.save_blocking(&table(generation)), Ok(generation));
    store.into_flash().ops
}

/// Cut points, and how many of them booted the old table and the new one.
#[derive(Debug, Default)]
struct Cuts {
    cuts: u32,
    kept_old: u32,
    got_new: u32,
}

/// Cuts the power at every operation of a save, the write's double word torn as `tear`
/// says, from 46 starting states; each must boot to the old table or the new one, whole,
/// and the store must take a complete save after it.
fn cut_everywhere(tear: Tear) -> Cuts {
    let mut seen = Cuts::default();
    // From an empty store through more than one lap of the 4 pages (page changes and the
    // erases they need fall inside some of these saves).
    for before in 0..=45_u32 {
        let flash = after_saves(before);
        let old = load(&flash);
        assert_eq!(old.generation, before);
        let new = before + 1;
        let total = save_ops(&flash, new);
        for budget in 0..total {
            seen.cuts += 1;
            let at = format!("{tear:?} cut at {budget} of {total} (old {before})");
            let mut cut = flash.reboot();
            cut.budget = Some(budget);
            cut.tear = tear;
            let mut store = open(cut);
            store.load_blocking().unwrap();
            assert!(store.save_blocking(&table(new)).is_err(), "{at}");
            let after_cut = store.into_flash().reboot();
            let booted = open(after_cut.reboot())
                .load_blocking()
                .unwrap_or_else(|e| panic!("{at}: {e}"));
            let expected_entries = |generation| {
                if generation == 0 {
                    Vec::new()
                } else {
                    table(generation)
                }
            };
            match booted.generation {
                g if g == before => {
                    assert_eq!(
                        booted.entries.as_slice(),
                        expected_entries(before).as_slice(),
                        "{at}"
                    );
                    seen.kept_old += 1;
                }
                g if g == new => {
                    assert_eq!(booted.entries.as_slice(), table(new).as_slice(), "{at}");
                    seen.got_new += 1;
                }
                g => panic!("generation {g} after a {at}"),
            }
            // And the store goes on: the next save after the cut is complete, twice (the
            // second on a fresh boot, which no longer knows what the first one learnt).
            let mut flash = after_cut;
            for _ in 0..2 {
                let mut store = open(flash.reboot());
                let loaded = store.load_blocking().unwrap();
                let next = loaded.generation + 1;
                assert_eq!(store.save_blocking(&table(next)), Ok(next), "after a {at}");
                flash = store.into_flash();
                assert_eq!(load(&flash).entries.as_slice(), table(next).as_slice());
            }
        }
    }
    seen
}

#[test]
fn every_cut_point_of_a_save_boots_to_the_old_or_the_new_table_whole() {
    for tear in Tear::ALL {
        let seen = cut_everywhere(tear);
        println!(
            "{tear:?}: {} cut points, {} booted the old table, {} the new one",
            seen.cuts, seen.kept_old, seen.got_new
        );
        // Measured: every cut before the save returned kept the old table (the item is
        // valid only once its last double word is written); a store that showed the new
        // table early would still pass, one that showed anything else would not.
        assert_eq!(seen.kept_old + seen.got_new, seen.cuts);
        assert!(seen.cuts > 1000, "{seen:?}");
    }
}

/// The flash after `before` saves and a save cut at `budget` tearing its double word as
/// `tear` says, rebooted.
fn torn(before: u32, budget: u64, tear: Tear) -> CutFlash {
    let mut cut = after_saves(before);
    cut.budget = Some(budget);
    cut.tear = tear;
    let mut store = open(cut);
    store.load_blocking().unwrap();
    assert!(store.save_blocking(&table(before + 1)).is_err());
    store.into_flash().reboot()
}

#[test]
fn a_cut_in_the_save_that_recovers_from_a_torn_word_is_counted() {
    // A torn double word that refuses programming makes the next save erase the range and
    // write the table anew: a second cut inside that save can lose the table. Counted here
    // (the README's figure), over the first lap of the pages.
    let (mut torn_cuts, mut recoveries, mut cuts, mut lost) = (0, 0, 0, 0);
    for before in 0..=10_u32 {
        let total = save_ops(&after_saves(before), before + 1);
        for budget in 0..total {
            for tear in [Tear::LooksErased, Tear::FirstHalf] {
                torn_cuts += 1;
                let flash = torn(before, budget, tear);
                let old = load(&flash).generation;
                let next = old + 1;
                let ops = save_ops(&flash, next);
                // A save that erases is the recovery (an ordinary save erases a page at
                // most, and only when it changes pages).
                let mut probe = open(flash.reboot());
                probe.load_blocking().unwrap();
                probe.save_blocking(&table(next)).unwrap();
                let erases: u32 = probe.into_flash().erases.iter().sum::<u32>()
                    - flash.erases.iter().sum::<u32>();
                if erases < 4 {
                    continue;
                }
                recoveries += 1;
                for second in 0..ops {
                    cuts += 1;
                    let mut cut = flash.reboot();
                    cut.budget = Some(second);
                    let mut store = open(cut);
                    store.load_blocking().unwrap();
                    let _ = store.save_blocking(&table(next));
                    let booted = open(store.into_flash().reboot()).load_blocking().unwrap();
                    match booted.generation {
                        g if g == old || g == next => {}
                        0 => lost += 1,
                        g => panic!("generation {g} (old {old})"),
                    }
                }
            }
        }
    }
    println!(
        "{torn_cuts} torn cuts, {recoveries} of them made the next save a recovery; \
         {cuts} cut points in those, {lost} lost the table (booted on nothing stored)"
    );
    assert!(
        recoveries > 0 && lost > 0 && lost < cuts,
        "{recoveries} {cuts} {lost}"
    );
}

#[test]
fn a_complete_save_reads_back_after_a_reboot() {
    let flash = after_saves(3);
    let table3 = load(&flash);
    assert_eq!(table3.generation, 3);
    assert_eq!(table3.entries.as_slice(), table(3).as_slice());
    assert_eq!(
        open(flash.reboot()).generation(),
        0,
        "nothing read before load"
    );
}

/// Saves `saves` tables on `pages` pages; (erases per page, double words written).
fn wear(pages: usize, saves: u32) -> (Vec<u32>, u64) {
    let range = 0..(pages * PAGE) as u32;
    let mut store = ParamStore::open(CutFlash::new(pages), range.clone()).unwrap();
    store.load_blocking().unwrap();
    for generation in 1..=saves {
        store.save_blocking(&table(generation)).unwrap();
    }
    let flash = store.into_flash();
    let mut reopened = ParamStore::open(flash.reboot(), range).unwrap();
    assert_eq!(reopened.load_blocking().unwrap().generation, saves);
    (flash.erases, flash.word_writes)
}

#[test]
fn wear_and_capacity_figures() {
    let saves = 2000_u32;
    for pages in [PAGES, 2 * PAGES] {
        let (per_page, word_writes) = wear(pages, saves);
        let erases: u32 = per_page.iter().sum();
        let most = *per_page.iter().max().unwrap();
        let least = *per_page.iter().min().unwrap();
        // Pages are used in turn: wear is even within one erase.
        assert!(most - least <= 1, "{per_page:?}");
        let saves_per_erase = f64::from(saves) / f64::from(erases);
        let words_per_save = word_writes as f64 / f64::from(saves);
        let lifetime = 10_000.0 * f64::from(saves) / f64::from(most);
        println!(
            "{saves} saves of {ENTRIES} entries on {pages} pages: {erases} erases \
             ({per_page:?} per page), {saves_per_erase:.2} saves per erase, \
             {words_per_save:.1} double words per save, \
             {lifetime:.0} saves before a page reaches 10k cycles"
        );
        assert!(saves_per_erase > 5.0, "{saves_per_erase}");
    }
}
