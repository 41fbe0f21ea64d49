generated_kin::arm!(file = "no/such/table.dh");

fn main() {}
