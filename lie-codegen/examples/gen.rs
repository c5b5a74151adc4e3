fn main() {
    let p = std::env::args().nth(1).unwrap();
    let k: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let sys = lie_core::system::System::from_file(std::path::Path::new(&p)).unwrap();
    print!("{}", lie_codegen::generate(&sys, k, &p).unwrap().source);
}
