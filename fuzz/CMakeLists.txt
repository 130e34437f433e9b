# fuzz: pending
