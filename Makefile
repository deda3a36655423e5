# The two commands of the README's Quick start, plus helpers. Everything builds under build/.
.PHONY: run test bench format tidy clean

run:    ## the simulated cell, headless, lockstep: case (vi) on the 5 m/min circle; prints the report
	@bash scripts/run

test:   ## install what is missing, build, run every gtest and rostest; ends with "N passed, N failed"
	@bash scripts/test

bench:  ## Google Benchmark figures (not a test)
	@bash scripts/bench

format: ## clang-format every C++ file in place
	@find include src test benchmark -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

tidy:   ## clang-tidy (ROS naming, bugprone, performance) over the ROS-free core
	@cmake -S cmake/standalone -B build/core -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
	@clang-tidy -p build/core $$(find src/design src/control src/plant src/drive src/path src/metrics src/identify src/config src/program -name '*.cpp' -not -path '*/rs274/*')

clean:
	rm -rf build
