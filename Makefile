# The two commands of the README's Quick start, plus helpers. Everything builds under build/.
.PHONY: run test bench format clean

run:    ## design the paper's controllers (later: run the simulated cell headless)
	@bash scripts/run

test:   ## install what is missing, build, run every gtest and rostest; ends with "N passed, N failed"
	@bash scripts/test

bench:  ## Google Benchmark figures (not a test)
	@bash scripts/bench

format: ## clang-format every C++ file in place
	@find include src test benchmark -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
