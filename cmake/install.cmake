# What `cmake --install BUILD --prefix P` puts under P (the program's own rule is in
# cli/CMakeLists.txt): P/bin/vivfarm, the documentation in P/share/doc/vivfarm (README.md
# at the top and docs/ beside it, as the README's links expect), the example decks and
# studies in P/share/vivfarm/examples and the deployment scripts (Slurm) in
# P/share/vivfarm/deploy. The test packaging.install (tests/packaging) checks the result.
install(FILES README.md LICENSE CHANGELOG.md CONTRIBUTING.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vivfarm/examples)
install(DIRECTORY deploy/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vivfarm/deploy USE_SOURCE_PERMISSIONS)
