//! The Arrow types pandas and pyarrow write for what cranesim writes as
//! Utf8 and List (issue 38 item 7): a results file rewritten by
//! `pd.read_parquet(f).to_parquet(f)` or `pq.write_table` holds LargeUtf8
//! (pandas' `string[pyarrow]`), Utf8View, dictionary-encoded strings
//! (`category`) and large lists. The values are the same, so every reader
//! casts them to the types it expects before it looks at them.

use arrow_array::RecordBatch;
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use std::sync::Arc;

/// The type cranesim writes for `t`: Utf8 for any string encoding, List
/// for a large list or list view (its items likewise), a dictionary's
/// value type; `t` itself otherwise.
pub fn canonical_type(t: &DataType) -> DataType {
    match t {
        DataType::LargeUtf8 | DataType::Utf8View => DataType::Utf8,
        DataType::Dictionary(_, value) => canonical_type(value),
        DataType::LargeList(item)
        | DataType::List(item)
        | DataType::ListView(item)
        | DataType::LargeListView(item) => DataType::List(Arc::new(canonical_field(item))),
        other => other.clone(),
    }
}

/// `f` with its type made canonical (name, nullability, metadata kept).
pub fn canonical_field(f: &Field) -> Field {
    f.clone().with_data_type(canonical_type(f.data_type()))
}

/// `schema` with every field's type made canonical (metadata kept).
pub fn canonical_schema(schema: &Schema) -> SchemaRef {
    let fields: Vec<Field> = schema.fields().iter().map(|f| canonical_field(f)).collect();
    Arc::new(Schema::new_with_metadata(fields, schema.metadata().clone()))
}

/// `batch` with every column cast to its canonical type (unchanged when
/// it already is); `what` names the file in an error.
pub fn canonical_batch(batch: RecordBatch, what: &str) -> Result<RecordBatch, String> {
    let schema = batch.schema();
    if schema
        .fields()
        .iter()
        .all(|f| canonical_type(f.data_type()) == *f.data_type())
    {
        return Ok(batch);
    }
    let target = canonical_schema(&schema);
    let columns = batch
        .columns()
        .iter()
        .zip(target.fields())
        .map(|(c, f)| {
            arrow_cast::cast(c, f.data_type())
                .map_err(|e| format!("{what}: column `{}` ({}): {e}", f.name(), c.data_type()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    RecordBatch::try_new(target, columns).map_err(|e| format!("{what}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::types::Int32Type;
    use arrow_array::{Array, DictionaryArray, LargeStringArray, StringArray};

    #[test]
    fn large_and_dictionary_strings_read_as_utf8() {
        let large: Arc<dyn Array> = Arc::new(LargeStringArray::from(vec!["ok", "error"]));
        let dict: Arc<dyn Array> = Arc::new(
            vec!["ok", "ok"]
                .into_iter()
                .collect::<DictionaryArray<Int32Type>>(),
        );
        let schema = Arc::new(Schema::new(vec![
            Field::new("status", large.data_type().clone(), false),
            Field::new("model", dict.data_type().clone(), false),
        ]));
        let b = canonical_batch(RecordBatch::try_new(schema, vec![large, dict]).unwrap(), "t").unwrap();
        let s = b.column(0).as_any().downcast_ref::<StringArray>().unwrap();
        assert_eq!(s.value(1), "error");
        let m = b.column(1).as_any().downcast_ref::<StringArray>().unwrap();
        assert_eq!(m.value(0), "ok");
    }

    #[test]
    fn large_lists_of_large_strings_read_as_lists_of_utf8() {
        let item = Arc::new(Field::new("item", DataType::LargeUtf8, true));
        let t = DataType::LargeList(item);
        let want = DataType::List(Arc::new(Field::new("item", DataType::Utf8, true)));
        assert_eq!(canonical_type(&t), want);
        let mut b =
            arrow_array::builder::LargeListBuilder::new(arrow_array::builder::LargeStringBuilder::new());
        b.values().append_value("p2_hold");
        b.append(true);
        b.append(true);
        let list: Arc<dyn Array> = Arc::new(b.finish());
        let schema = Arc::new(Schema::new(vec![Field::new(
            "undefined",
            list.data_type().clone(),
            true,
        )]));
        let out = canonical_batch(RecordBatch::try_new(schema, vec![list]).unwrap(), "t").unwrap();
        let l = out
            .column(0)
            .as_any()
            .downcast_ref::<arrow_array::ListArray>()
            .unwrap();
        assert_eq!(l.value_length(0), 1);
        assert_eq!(l.value_length(1), 0);
        assert_eq!(out.schema().field(0).data_type(), &want);
    }
}
