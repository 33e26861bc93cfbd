# dem::estimator — see issue 3 (filled in by the estimator work)
