# storage: pending
