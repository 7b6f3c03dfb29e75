//! Every registered task passes the task checker (Gymnasium's env checker, for spp-bench).

use spp_benchmark::check_task;

#[test]
fn every_registered_task_passes_the_checker() {
    let factories = spp_tasks::task_factories().unwrap();
    assert!(!factories.is_empty());
    // One thread per task: the checks are independent and the slowest task sets the time.
    std::thread::scope(|scope| {
        for f in &factories {
            scope.spawn(move || {
                let report =
                    check_task(f.as_ref(), &Default::default()).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(report.combinations, f.splits().len() * f.obs_modes().len() * 2);
                assert!(
                    f.splits().iter().any(|s| s.role == spp_benchmark::SplitRole::Train),
                    "{} has no train split",
                    f.id()
                );
            });
        }
    });
}

#[test]
fn the_checker_catches_a_task_that_ignores_its_seed() {
    let f = spp_tasks::line::LineWorldFactory::new().unwrap();
    // A split whose start range is a single cell makes every seed give the same start.
    let text =
        "task = \"line\"\nname = \"one\"\nrole = \"train\"\ndescription = \"d\"\nepisodes = 1\n\
        [config]\nstart_min = 5\nstart_max = 5\n";
    struct OneCell(spp_tasks::line::LineWorldFactory, Vec<spp_benchmark::SplitDef>);
    impl spp_benchmark::TaskFactory for OneCell {
        fn id(&self) -> spp_benchmark::TaskId {
            self.0.id()
        }
        fn description(&self) -> String {
            String::new()
        }
        fn splits(&self) -> &[spp_benchmark::SplitDef] {
            &self.1
        }
        fn make(
            &self,
            r: &spp_benchmark::TaskRequest<'_>,
        ) -> Result<Box<dyn spp_benchmark::Task>, spp_benchmark::TaskError> {
            self.0.make(r)
        }
    }
    let one = OneCell(f, vec![spp_benchmark::SplitDef::parse("one.toml", text).unwrap()]);
    let err = check_task(&one, &Default::default()).unwrap_err();
    assert_eq!(err.check, "seed use", "{err}");
}
