//! Contacts: the geometric kernels that find them ([`kernel`]), the paper's contact law that
//! turns them into forces ([`law`]), and the lists of candidate pairs with their history
//! ([`ContactList`]).

pub mod balance;
pub mod kernel;
pub mod law;
mod list;
pub mod partition;

pub use list::ContactList;
