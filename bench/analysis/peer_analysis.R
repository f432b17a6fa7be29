#!/usr/bin/env Rscript
# The peer of `preylab analyze` in plain GNU R (stats + coin), for the speed comparison in
# docs/benchmarks.md: Friedman over all blocks and per setup, pairwise one-tailed approximate
# permutation tests (coin::symmetry_test, B resamples) with Holm, for efficiency and captured
# prey; capture percentages; box plots and specialization histograms to PNG.
# Usage: Rscript peer_analysis.R RUN_METRICS_CSV ROBOTS_CSV OUT_DIR B
suppressPackageStartupMessages(library(coin))
args <- commandArgs(trailingOnly = TRUE)
runs <- read.csv(args[1])
robots <- read.csv(args[2])
out <- args[3]
B <- as.integer(args[4])
dir.create(out, showWarnings = FALSE, recursive = TRUE)
set.seed(1)

runs <- runs[runs$source == "sim", ]
runs$block <- factor(paste(runs$setup, runs$instance_id, runs$seed))
runs$strategy <- factor(runs$strategy)
results <- list()
for (metric in c("efficiency_prey_per_duty_h", "retrieved_prey")) {
  for (scope in c("all", unique(runs$setup))) {
    d <- if (scope == "all") runs else runs[runs$setup == scope, ]
    d <- droplevels(d)
    m <- xtabs(as.formula(paste(metric, "~ block + strategy")), data = d)
    f <- friedman.test(unclass(m))
    s <- levels(d$strategy)
    p <- c()
    for (i in 1:(length(s) - 1)) for (j in (i + 1):length(s)) {
      x <- m[, s[i]] - m[, s[j]]
      alt <- if (sum(x) >= 0) "greater" else "less"
      pair <- data.frame(y = c(m[, s[i]], m[, s[j]]), g = factor(rep(c("a", "b"), each = nrow(m))),
                         b = factor(rep(seq_len(nrow(m)), 2)))
      t <- symmetry_test(y ~ g | b, data = pair, distribution = approximate(nresample = B),
                         alternative = alt, teststat = "scalar")
      p <- c(p, pvalue(t))
    }
    results[[paste(metric, scope)]] <- list(friedman = f$statistic, p = f$p.value, holm = p.adjust(p, "holm"))
  }
}
capture <- aggregate(cbind(retrieved_prey, appeared_prey) ~ setup + strategy, data = runs, FUN = sum)
capture$percent <- 100 * capture$retrieved_prey / capture$appeared_prey
write.csv(capture, file.path(out, "capture_percent.csv"), row.names = FALSE)
for (size in unique(runs$colony_size_from_setup <- sub("x.*", "", runs$setup))) {
  png(file.path(out, paste0("efficiency_", size, ".png")), width = 800, height = 600)
  d <- runs[runs$colony_size_from_setup == size, ]
  boxplot(efficiency_prey_per_duty_h ~ strategy + setup, data = d)
  dev.off()
}
robots <- robots[robots$source == "sim", ]
for (setup in unique(robots$setup)) for (strategy in unique(robots$strategy)) {
  v <- robots$final_rest_equivalent_s[robots$setup == setup & robots$strategy == strategy]
  v <- v[!is.na(v)]
  if (length(v) == 0) next
  png(file.path(out, paste0("hist_", setup, "_", strategy, ".png")), width = 600, height = 400)
  hist(v, breaks = seq(0, max(700, ceiling(max(v) / 20) * 20), by = 20), main = paste(setup, strategy))
  dev.off()
}
print(results[["efficiency_prey_per_duty_h all"]])
