# Campaign logic (expansion, sharding, merge, criteria, JUnit, baseline, scenario writer): unit.
# The netrec-campaign binary end to end against a fake runner (fake_netrec_hil.py; processes,
# Python, plots, a few seconds): integration.
netrec_add_gtest(NAME test_campaign SOURCES test_campaign.cpp LIBS netrec_campaign LABELS unit)
netrec_add_gtest(NAME test_campaign_cli SOURCES test_campaign_cli.cpp LIBS netrec_campaign LABELS integration TIMEOUT 600
  ENV "NETREC_LCM_PYTHON=${NETREC_LCM_PYTHON_DIR}")
add_dependencies(test_campaign_cli netrec-campaign netrec_lcmtypes_gen)
# The shard contract: Slurm / Kubernetes / CI job files executed as each engine would, status,
# resume, history (fake runner; PyYAML reads the YAML).
netrec_add_gtest(NAME test_campaign_shards SOURCES test_campaign_shards.cpp LIBS nlohmann_json::nlohmann_json LABELS integration TIMEOUT 600)
add_dependencies(test_campaign_shards netrec-campaign)
# scripts/peak-distribution against numpy.percentile on a synthetic campaign folder.
netrec_add_gtest(NAME test_peak_distribution SOURCES test_peak_distribution.cpp LIBS nlohmann_json::nlohmann_json LABELS integration)

# The real thing: smoke campaign through the HIL engineer's netrec-hil (a whole catch per scenario).
if(TARGET netrec-hil)
  add_test(NAME campaign_smoke
    COMMAND netrec-campaign run ${CMAKE_SOURCE_DIR}/hil/campaigns/smoke.toml --out ${CMAKE_BINARY_DIR}/campaign-smoke
            -j 2 --force --runner $<TARGET_FILE:netrec-hil>)
  math(EXPR _smoke_timeout "600 * ${NETREC_SANITIZER_TIMEOUT_FACTOR}")
  set_tests_properties(campaign_smoke PROPERTIES LABELS hil TIMEOUT ${_smoke_timeout}
    ENVIRONMENT "NETREC_LCM_PYTHON=${NETREC_LCM_PYTHON_DIR};NETREC_PYTHON=${NETREC_PYTHON};${NETREC_SANITIZER_ENV}")
endif()

# report.html of 10,000 runs in headless Chromium (no console errors, pagination, screenshot).
if(NETREC_BUILD_BENCH)
  netrec_add_gtest(NAME test_report_browser SOURCES test_report_browser.cpp LIBS nlohmann_json::nlohmann_json LABELS integration TIMEOUT 300)
  add_dependencies(test_report_browser bench_campaign_scale)
endif()

# The same through a real single-node Slurm the test starts (munged, slurmctld, slurmd).
if(TARGET netrec-hil)
  netrec_add_gtest(NAME test_campaign_slurm SOURCES test_campaign_slurm.cpp LIBS nlohmann_json::nlohmann_json LABELS slurm TIMEOUT 1200
    ENV "NETREC_LCM_PYTHON=${NETREC_LCM_PYTHON_DIR}")
  add_dependencies(test_campaign_slurm netrec-campaign netrec-hil)
endif()

netrec_add_fuzzer(NAME fuzz_campaign_spec SOURCES fuzz_campaign_spec.cpp LIBS netrec_campaign
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
netrec_add_fuzzer(NAME fuzz_campaign_results SOURCES fuzz_campaign_results.cpp LIBS netrec_campaign
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus_results)
